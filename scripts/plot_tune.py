#!/usr/bin/env python3
"""plot_tune.py DIR: the Pareto plot of a `legotracker tune` run.

Reads DIR/trials.csv (one row per trial) and DIR/pareto.json, writes
DIR/pareto.png: ball recall against precision for every trial, coloured by
tracking time per frame, the Pareto front (no other trial has higher recall,
higher precision and lower time) circled and the best trial starred.
Needs Debian's python3-matplotlib; `tune` runs it (a copy compiled into the
binary) and only warns when it fails.
"""
import csv
import json
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def main(out_dir):
    with open(os.path.join(out_dir, "trials.csv"), newline="") as f:
        rows = list(csv.DictReader(f))
    with open(os.path.join(out_dir, "pareto.json")) as f:
        pareto = json.load(f)
    front = {t["index"] for t in pareto["front"]}
    best = pareto["best_index"]

    def num(row, key):
        try:
            return float(row[key])
        except (KeyError, ValueError):
            return float("nan")

    recall = [num(r, "ball_recall") for r in rows]
    precision = [num(r, "ball_precision") for r in rows]
    time = [num(r, "per_frame_ms") for r in rows]
    fig, ax = plt.subplots(figsize=(6.4, 4.8), dpi=100)
    sc = ax.scatter(recall, precision, c=time, cmap="viridis", s=28, label="trial")
    fig.colorbar(sc, ax=ax, label="tracking time per frame (ms)")
    fx = [recall[i] for i, r in enumerate(rows) if int(r["index"]) in front]
    fy = [precision[i] for i, r in enumerate(rows) if int(r["index"]) in front]
    ax.scatter(fx, fy, facecolors="none", edgecolors="red", s=90, label="Pareto front")
    bi = [i for i, r in enumerate(rows) if int(r["index"]) == best]
    if bi:
        ax.scatter([recall[bi[0]]], [precision[bi[0]]], marker="*", c="black", s=160,
                   label="best objective")
    ax.set_xlabel("ball recall (pooled over the set)")
    ax.set_ylabel("ball precision (pooled over the set)")
    ax.set_title("tune: %d trials" % len(rows))
    ax.legend(loc="best")
    fig.tight_layout()
    fig.savefig(os.path.join(out_dir, "pareto.png"))


if __name__ == "__main__":
    if len(sys.argv) != 2:
        sys.exit("usage: plot_tune.py DIR")
    main(sys.argv[1])
