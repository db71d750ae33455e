#!/usr/bin/env python3
"""Draws plane_study.png from the study.json and plane_study.csv of
`legotracker study plane` (usage: plot_plane_study.py DIR [OUT.png]).

Top: the plane speed's error (estimate - truth, mph) over the pitch's release x
for the first configuration's two cameras, coloured by the pitcher's hand.
Bottom: each side's mean plane error (all plays, right- and left-handers
apart) over the depression angle and over the camera's distance from the
plane, for every configuration; the multi-block fit's mean error beside it."""
import csv
import json
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def main():
    if len(sys.argv) < 2:
        sys.exit("usage: plot_plane_study.py DIR [OUT.png]")
    folder = sys.argv[1]
    out = sys.argv[2] if len(sys.argv) > 2 else os.path.join(folder, "plane_study.png")
    with open(os.path.join(folder, "study.json")) as f:
        study = json.load(f)
    with open(os.path.join(folder, "plane_study.csv")) as f:
        rows = list(csv.DictReader(f))
    first = study["configs"][0]["name"]
    fig, axes = plt.subplots(2, 2, figsize=(12, 9))
    for k, side in enumerate(["third_base", "first_base"]):
        ax = axes[0][k]
        for hand, colour, label in [("R", "tab:red", "RHP"), ("L", "tab:blue", "LHP")]:
            pts = [(float(r["release_x_m"]), float(r["plane_error_mph"])) for r in rows
                   if r["config"] == first and r["side"] == side and r["hand"] == hand
                   and r["plane_error_mph"] != ""]
            if pts:
                ax.scatter([p[0] for p in pts], [p[1] for p in pts], s=10, c=colour,
                           label=f"{label} ({len(pts)})", alpha=0.7)
        multi = [float(r["multi_block_error_mph"]) for r in rows
                 if r["config"] == first and r["side"] == side
                 and r["multi_block_error_mph"] != ""]
        s = next(s for s in study["configs"][0]["sides"] if s["side"] == side)
        ax.axhline(0, color="grey", lw=0.8)
        ax.set_title(f"{first}, {side} camera x = {s['camera_position_m'][0]:.0f} m: "
                     f"mean {s['plane_error']['mean_mph']:.2f} mph")
        ax.set_xlabel("release x (m; + = first-base side)")
        ax.set_ylabel("plane speed error (mph)")
        if multi:
            ax.scatter([], [], c="k", s=10,
                       label=f"multi-block mean {sum(multi) / len(multi):.2f} mph")
        ax.legend(fontsize=8)
    markers = {"third_base": "o", "first_base": "s"}
    groups = [("plane_error", "black", "all"), ("plane_error_rhp", "tab:red", "RHP"),
              ("plane_error_lhp", "tab:blue", "LHP")]
    for k, (key, label) in enumerate([("depression_deg", "depression angle to mid-pitch (deg)"),
                                      ("plane_distance_m", "camera distance from the plane (m)")]):
        ax = axes[1][k]
        for side, marker in markers.items():
            for stat, colour, who in groups:
                xs, ys = [], []
                for c in study["configs"]:
                    for s in c["sides"]:
                        if s["side"] == side and s[stat]["mean_mph"] is not None:
                            xs.append(s[key])
                            ys.append(s[stat]["mean_mph"])
                ax.scatter(xs, ys, marker=marker, s=22, alpha=0.7,
                           facecolors=colour if who != "all" else "none", edgecolors=colour,
                           label=f"plane, {side}, {who}")
        xs = [c["sides"][0][key] for c in study["configs"]
              if c["multi_block_error"]["mean_mph"] is not None]
        ys = [c["multi_block_error"]["mean_mph"] for c in study["configs"]
              if c["multi_block_error"]["mean_mph"] is not None]
        ax.scatter(xs, ys, marker="x", color="tab:green", label="multi-block (both cameras)")
        ax.axhline(0, color="grey", lw=0.8)
        ax.set_xlabel(label)
        ax.set_ylabel("mean error (mph)")
        ax.legend(fontsize=7, ncol=2)
    truth = ("truth at 50 ft (start_speed)" if study.get("truth_speed") == "start_50ft"
             else "truth at release")
    fig.suptitle(f"Plane vs 3D speed, {study['plays']} plays, estimate - {truth}; "
                 f"noise {study['pixel_noise_px']} px")
    fig.tight_layout()
    fig.savefig(out, dpi=110)
    print(f"wrote {out}")


if __name__ == "__main__":
    main()
