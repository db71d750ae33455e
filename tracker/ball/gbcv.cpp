#include "tracker/ball/gbcv.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <utility>

#include "tracker/core/input_error.h"
#include "tracker/core/option_check.h"

namespace lego {

namespace {

// A graph edge: candidate `from` of frame t to candidate `to` of frame t+1
// (flat node indices).
struct Edge {
  int from;
  int to;
};

// A ball triple as a transition between two edges sharing the middle node.
struct Transition {
  int next_edge;
  double confidence;
};

// A chain of ball triples: nodes in consecutive frames, triple_confidence[i]
// is C of (nodes[i], nodes[i+1], nodes[i+2]).
struct Segment {
  std::vector<int> nodes;
  std::vector<double> triple_confidence;
};

// Longest-then-most-confident ordering of chain scores.
bool Better(int len_a, double sum_a, int len_b, double sum_b) {
  return len_a > len_b || (len_a == len_b && sum_a > sum_b);
}

}  // namespace

void GbcvOptions::Check() const {
  const OptionCheck require("GbcvOptions");
  require(std::isfinite(min_dist_px) && min_dist_px >= 0, "min_dist_px",
          fmt::format("finite and >= 0, got {:f}", min_dist_px));
  require(std::isfinite(max_dist_px) && max_dist_px > min_dist_px, "max_dist_px",
          fmt::format("finite and > min_dist_px ({:f}), got {:f}", min_dist_px, max_dist_px));
  require(std::isfinite(slope_weight) && slope_weight >= 0, "slope_weight",
          fmt::format("finite and >= 0, got {:f}", slope_weight));
  require(std::isfinite(distance_weight) && distance_weight >= 0, "distance_weight",
          fmt::format("finite and >= 0, got {:f}", distance_weight));
  require(std::isfinite(confidence_threshold) && confidence_threshold >= 0, "confidence_threshold",
          fmt::format("finite and >= 0, got {:f}", confidence_threshold));
  require(std::isfinite(merge_slope_tolerance) && merge_slope_tolerance > 0 &&
              merge_slope_tolerance <= 2,
          "merge_slope_tolerance", fmt::format("in (0, 2], got {:f}", merge_slope_tolerance));
  require(
      std::isfinite(merge_min_step_ratio) && merge_min_step_ratio >= 0 && merge_min_step_ratio <= 1,
      "merge_min_step_ratio", fmt::format("in [0, 1], got {:f}", merge_min_step_ratio));
  require(std::isfinite(contrast_sign_margin) && contrast_sign_margin >= 0, "contrast_sign_margin",
          fmt::format("finite and >= 0, got {:f}", contrast_sign_margin));
  require(max_gap_frames >= 0, "max_gap_frames", fmt::format(">= 0, got {}", max_gap_frames));
  require(min_track_length >= 3, "min_track_length",
          fmt::format(">= 3 (one ball triple), got {}", min_track_length));
}

double BallTrack2d::MeanContrast() const {
  if (points.empty()) return 0;
  double sum = 0;
  for (const BallObservation& p : points) sum += p.contrast;
  return sum / static_cast<double>(points.size());
}

double SlopeSimilarity(const Eigen::Vector2d& step1, const Eigen::Vector2d& step2) {
  const double n1 = step1.norm(), n2 = step2.norm();
  if (!(n1 > 0) || !(n2 > 0)) return 0;
  return 1.0 - 0.5 * (step1 / n1 - step2 / n2).norm();
}

double DistanceSimilarity(double d1, double d2) {
  if (!(d1 > 0) || !(d2 > 0)) return 0;
  return std::min(d1 / d2, d2 / d1);
}

bool ContrastSignsConflict(double contrast_a, double contrast_b, const GbcvOptions& options) {
  if (!options.split_by_contrast_sign) return false;
  const double m = options.contrast_sign_margin;
  return (contrast_a > m && contrast_b < -m) || (contrast_a < -m && contrast_b > m);
}

double TripleConfidence(const Eigen::Vector2d& p0, const Eigen::Vector2d& p1,
                        const Eigen::Vector2d& p2, const GbcvOptions& options) {
  const Eigen::Vector2d s1 = p1 - p0, s2 = p2 - p1;
  return options.slope_weight * SlopeSimilarity(s1, s2) +
         options.distance_weight * DistanceSimilarity(s1.norm(), s2.norm());
}

namespace {

// The candidates as one flat node list, frame by frame.
struct Nodes {
  std::vector<const MotionCandidate*> nodes;
  std::vector<int> node_frame;   // frame of each node
  std::vector<int> frame_begin;  // nodes of frame t: [frame_begin[t], frame_begin[t + 1])
  int size() const { return static_cast<int>(nodes.size()); }
};

// Nodes stage. Guarantees: every candidate is a node, in frame order and in
// list order within a frame; frame_begin has num_frames + 1 entries. Throws
// InputError for a candidate whose frame field is not its list index.
Nodes CollectNodes(const std::vector<std::vector<MotionCandidate>>& candidates_per_frame) {
  const int num_frames = static_cast<int>(candidates_per_frame.size());
  Nodes n;
  n.frame_begin.assign(num_frames + 1, 0);
  CheckCandidateFrames(candidates_per_frame, "TrackAllBallCandidates");
  for (int t = 0; t < num_frames; ++t) {
    n.frame_begin[t] = n.size();
    for (const MotionCandidate& c : candidates_per_frame[t]) {
      n.nodes.push_back(&c);
      n.node_frame.push_back(t);
    }
  }
  n.frame_begin[num_frames] = n.size();
  return n;
}

// The edges between consecutive frames and, per node, its incoming and
// outgoing edges (indices into edges).
struct EdgeGraph {
  std::vector<Edge> edges;
  std::vector<std::vector<int>> in_edges, out_edges;
  int size() const { return static_cast<int>(edges.size()); }
};

// Edges stage. Guarantees: an edge joins every pair of nodes in frames t and
// t + 1 whose centroids are more than min_dist_px and at most max_dist_px
// apart and, with split_by_contrast_sign, whose contrasts are not opposite
// (ContrastSignsConflict); edges are ordered by their source frame (then source, then target
// node), so in_edges and out_edges are increasing.
EdgeGraph BuildEdges(const Nodes& n, const GbcvOptions& options) {
  const int num_frames = static_cast<int>(n.frame_begin.size()) - 1;
  EdgeGraph g;
  g.in_edges.resize(n.size());
  g.out_edges.resize(n.size());
  for (int t = 0; t + 1 < num_frames; ++t) {
    for (int a = n.frame_begin[t]; a < n.frame_begin[t + 1]; ++a) {
      for (int b = n.frame_begin[t + 1]; b < n.frame_begin[t + 2]; ++b) {
        const double d = (n.nodes[b]->centroid - n.nodes[a]->centroid).norm();
        if (ContrastSignsConflict(n.nodes[a]->contrast, n.nodes[b]->contrast, options)) continue;
        if (d > options.min_dist_px && d <= options.max_dist_px) {
          g.in_edges[b].push_back(g.size());
          g.out_edges[a].push_back(g.size());
          g.edges.push_back({a, b});
        }
      }
    }
  }
  return g;
}

// The ball triples: transitions[e1] holds each edge e2 continuing e1 through
// their shared node with its confidence; in_triple marks the edges of some
// triple.
struct Triples {
  std::vector<std::vector<Transition>> transitions;
  std::vector<bool> in_triple;
};

// Triples stage. Guarantees: a transition e1 -> e2 exists exactly when the
// triple's confidence C exceeds confidence_threshold; transitions[e1] is in
// increasing e2 order.
Triples FindTriples(const Nodes& n, const EdgeGraph& g, const GbcvOptions& options) {
  Triples tr;
  tr.transitions.resize(g.size());
  tr.in_triple.assign(g.size(), false);
  for (int b = 0; b < n.size(); ++b) {
    for (int e1 : g.in_edges[b]) {
      for (int e2 : g.out_edges[b]) {
        const double c = TripleConfidence(n.nodes[g.edges[e1].from]->centroid, n.nodes[b]->centroid,
                                          n.nodes[g.edges[e2].to]->centroid, options);
        if (c > options.confidence_threshold) {
          tr.transitions[e1].push_back({e2, c});
          tr.in_triple[e1] = tr.in_triple[e2] = true;
        }
      }
    }
  }
  return tr;
}

// DP segments stage: repeatedly takes the longest, then most confident, chain
// of ball triples over unused nodes (dynamic programming over edges, which are
// ordered by frame, so every edge is final before its transitions are read).
// Guarantees: segments are disjoint in nodes, each has >= 3 nodes in
// consecutive frames and one triple confidence per inner node, and they come
// out in the order they were taken (best first).
std::vector<Segment> ChainSegments(const EdgeGraph& g, const Triples& tr, int num_nodes) {
  const int num_edges = g.size();
  const std::vector<Edge>& edges = g.edges;
  std::vector<bool> used(num_nodes, false);
  std::vector<Segment> segments;
  std::vector<int> len(num_edges), prev(num_edges);
  std::vector<double> sum(num_edges), prev_conf(num_edges);
  while (true) {
    for (int e = 0; e < num_edges; ++e) {
      len[e] = 2;
      sum[e] = 0;
      prev[e] = -1;
      prev_conf[e] = 0;
    }
    int best = -1;
    for (int e1 = 0; e1 < num_edges; ++e1) {
      if (!tr.in_triple[e1] || used[edges[e1].from] || used[edges[e1].to]) continue;
      if (len[e1] >= 3 && (best < 0 || Better(len[e1], sum[e1], len[best], sum[best]))) {
        best = e1;
      }
      for (const Transition& t : tr.transitions[e1]) {
        const int e2 = t.next_edge;
        if (used[edges[e2].to]) continue;
        if (Better(len[e1] + 1, sum[e1] + t.confidence, len[e2], sum[e2])) {
          len[e2] = len[e1] + 1;
          sum[e2] = sum[e1] + t.confidence;
          prev[e2] = e1;
          prev_conf[e2] = t.confidence;
        }
      }
    }
    if (best < 0) break;
    Segment seg;
    for (int e = best; e >= 0; e = prev[e]) {
      seg.nodes.push_back(edges[e].to);
      if (prev[e] >= 0) seg.triple_confidence.push_back(prev_conf[e]);
      if (prev[e] < 0) seg.nodes.push_back(edges[e].from);
    }
    std::reverse(seg.nodes.begin(), seg.nodes.end());
    std::reverse(seg.triple_confidence.begin(), seg.triple_confidence.end());
    for (int node : seg.nodes) used[node] = true;
    segments.push_back(std::move(seg));
  }
  return segments;
}

// Per-segment summary for gap merging.
struct SegmentStats {
  int start, end;               // frames of the first and last node
  Eigen::Vector2d first, last;  // their centroids
  Eigen::Vector2d direction;    // normalized mean of the unit step directions
  double step;                  // mean step length per frame
};

// Guarantees: one summary per segment, in the same order; direction is a unit
// vector (or zero when the unit steps cancel out).
std::vector<SegmentStats> SummarizeSegments(const Nodes& n, const std::vector<Segment>& segments) {
  std::vector<SegmentStats> stats;
  for (const Segment& seg : segments) {
    SegmentStats s;
    s.start = n.node_frame[seg.nodes.front()];
    s.end = n.node_frame[seg.nodes.back()];
    s.first = n.nodes[seg.nodes.front()]->centroid;
    s.last = n.nodes[seg.nodes.back()]->centroid;
    Eigen::Vector2d dir_sum = Eigen::Vector2d::Zero();
    double step_sum = 0;
    for (size_t i = 1; i < seg.nodes.size(); ++i) {
      const Eigen::Vector2d step =
          n.nodes[seg.nodes[i]]->centroid - n.nodes[seg.nodes[i - 1]]->centroid;
      dir_sum += step.normalized();  // steps exceed min_dist_px >= 0, so are non-zero
      step_sum += step.norm();
    }
    s.direction =
        dir_sum.norm() > 0 ? Eigen::Vector2d(dir_sum.normalized()) : Eigen::Vector2d::Zero();
    s.step = step_sum / static_cast<double>(seg.nodes.size() - 1);
    stats.push_back(s);
  }
  return stats;
}

// Gap merge stage, in time order: each segment joins the best compatible track
// whose last segment ends at most max_gap_frames missing frames before it.
// Guarantees: every segment is in exactly one track; a track's segment indices
// are in time order and never overlap in frames.
std::vector<std::vector<int>> MergeGaps(const std::vector<SegmentStats>& stats,
                                        const GbcvOptions& options) {
  std::vector<int> order(stats.size());
  for (size_t i = 0; i < order.size(); ++i) order[i] = static_cast<int>(i);
  std::stable_sort(order.begin(), order.end(),
                   [&](int a, int b) { return stats[a].start < stats[b].start; });
  std::vector<std::vector<int>> tracks;  // segment indices, in time order
  for (int b : order) {
    const SegmentStats& sb = stats[b];
    int best_track = -1;
    double best_score = -1;
    for (size_t ti = 0; ti < tracks.size(); ++ti) {
      const SegmentStats& sa = stats[tracks[ti].back()];
      const int missing = sb.start - sa.end - 1;
      if (missing < 0 || missing > options.max_gap_frames) continue;
      if ((sa.direction - sb.direction).norm() >= options.merge_slope_tolerance) continue;
      const Eigen::Vector2d jump = sb.first - sa.last;
      if (!(jump.norm() > 0)) continue;
      if ((jump.normalized() - sa.direction).norm() >= options.merge_slope_tolerance) continue;
      const double jump_step = jump.norm() / (missing + 1);
      const double step_new = DistanceSimilarity(sa.step, sb.step);
      const double step_jump = DistanceSimilarity(sa.step, jump_step);
      if (std::min(step_new, step_jump) < options.merge_min_step_ratio) continue;
      // The paper's confidence on the segments' mean slopes and steps.
      const double score = options.slope_weight * SlopeSimilarity(sa.direction, sb.direction) +
                           options.distance_weight * step_new;
      if (score > best_score) {
        best_score = score;
        best_track = static_cast<int>(ti);
      }
    }
    if (best_track >= 0) {
      tracks[best_track].push_back(b);
    } else {
      tracks.push_back({b});
    }
  }
  return tracks;
}

// Ranking stage: assembles each track's observations (a node's confidence is
// the mean C of the triples containing it; the track's, the mean C of all its
// triples), drops tracks shorter than min_track_length and sorts the rest.
// Guarantees: best first (most points, then highest confidence), ties kept in
// track order.
std::vector<BallTrack2d> AssembleAndRank(const Nodes& n, const std::vector<Segment>& segments,
                                         const std::vector<std::vector<int>>& tracks,
                                         const GbcvOptions& options) {
  std::vector<BallTrack2d> result;
  for (const std::vector<int>& track : tracks) {
    BallTrack2d out;
    double conf_sum = 0;
    int conf_count = 0;
    for (int si : track) {
      const Segment& seg = segments[si];
      const int num = static_cast<int>(seg.nodes.size());
      for (int i = 0; i < num; ++i) {
        // Triples containing node i: those starting at i - 2, i - 1 and i.
        double c = 0;
        int count = 0;
        for (int j = std::max(0, i - 2); j <= std::min(i, num - 3); ++j) {
          c += seg.triple_confidence[j];
          ++count;
        }
        const MotionCandidate& cand = *n.nodes[seg.nodes[i]];
        BallObservation obs;
        obs.frame = n.node_frame[seg.nodes[i]];
        obs.pixel = cand.centroid;
        obs.confidence = count > 0 ? c / count : 0;
        obs.box = cand.box;
        obs.area_px = cand.area_px;
        obs.contrast = cand.contrast;
        out.points.push_back(obs);
      }
      for (double c : seg.triple_confidence) conf_sum += c;
      conf_count += static_cast<int>(seg.triple_confidence.size());
    }
    out.confidence = conf_count > 0 ? conf_sum / conf_count : 0;
    if (static_cast<int>(out.points.size()) >= options.min_track_length) {
      result.push_back(std::move(out));
    }
  }
  std::stable_sort(result.begin(), result.end(), [](const BallTrack2d& a, const BallTrack2d& b) {
    if (a.points.size() != b.points.size()) return a.points.size() > b.points.size();
    return a.confidence > b.confidence;
  });
  return result;
}

}  // namespace

void CheckCandidateFrames(const std::vector<std::vector<MotionCandidate>>& candidates_per_frame,
                          const std::string& caller) {
  for (size_t t = 0; t < candidates_per_frame.size(); ++t) {
    for (size_t j = 0; j < candidates_per_frame[t].size(); ++j) {
      const int frame = candidates_per_frame[t][j].frame;
      if (frame != static_cast<int>(t)) {
        throw InputError(fmt::format("{}: candidates_per_frame[{}][{}].frame", caller, t, j),
                         fmt::format("must equal its list index {}, got {}", t, frame));
      }
    }
  }
}

std::vector<BallTrack2d> TrackAllBallCandidates(
    const std::vector<std::vector<MotionCandidate>>& candidates_per_frame,
    const GbcvOptions& options) {
  options.Check();
  const Nodes nodes = CollectNodes(candidates_per_frame);
  const EdgeGraph graph = BuildEdges(nodes, options);
  const Triples triples = FindTriples(nodes, graph, options);
  const std::vector<Segment> segments = ChainSegments(graph, triples, nodes.size());
  const std::vector<SegmentStats> stats = SummarizeSegments(nodes, segments);
  const std::vector<std::vector<int>> tracks = MergeGaps(stats, options);
  return AssembleAndRank(nodes, segments, tracks, options);
}

BallTrack2d TrackBall(const std::vector<std::vector<MotionCandidate>>& candidates_per_frame,
                      const GbcvOptions& options) {
  std::vector<BallTrack2d> all = TrackAllBallCandidates(candidates_per_frame, options);
  if (all.empty()) return BallTrack2d();
  return std::move(all.front());
}

}  // namespace lego
