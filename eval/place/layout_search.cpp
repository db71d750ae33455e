#include "eval/place/layout_search.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <limits>
#include <mutex>

#include "tracker/core/parallel.h"

namespace lego {
namespace {

double Metric(const LayoutPrediction& p, PlacementObjective objective) {
  return objective == PlacementObjective::kReleaseSpeed ? p.release_speed_rms_mph : p.plate_rms_in;
}

bool Compatible(const std::vector<int>& layout, int c,
                const std::vector<PlacementCandidate>& candidates, double min_separation_m) {
  for (int other : layout) {
    if (other == c) return false;
    if ((candidates[other].position_m - candidates[c].position_m).norm() < min_separation_m) {
      return false;
    }
  }
  return true;
}

std::vector<int> Sorted(std::vector<int> v) {
  std::sort(v.begin(), v.end());
  return v;
}

}  // namespace

bool RanksBefore(const LayoutPrediction& a, const LayoutPrediction& b,
                 PlacementObjective objective) {
  if (a.feasible != b.feasible) return a.feasible;
  if (a.feasible) {
    if (a.objective != b.objective) return a.objective < b.objective;
  } else {
    if (a.fit_share != b.fit_share) return a.fit_share > b.fit_share;
    const double ma = Metric(a, objective), mb = Metric(b, objective);
    if (ma != mb) return ma < mb;
  }
  return Sorted(a.candidates) < Sorted(b.candidates);
}

std::vector<LayoutPrediction> SearchLayouts(const PlacementSpec& spec,
                                            const std::vector<PlacementCandidate>& candidates,
                                            const LayoutPredictor& predictor, int threads,
                                            const std::function<void(int, int)>& progress) {
  const int n = static_cast<int>(candidates.size());
  const int k = std::min(spec.blocks, n);
  auto better = [&](const LayoutPrediction& a, const LayoutPrediction& b) {
    return RanksBefore(a, b, spec.objective);
  };
  std::vector<LayoutPrediction> finals(n);
  std::atomic<int> done{0};
  std::mutex progress_mutex;
  ParallelRunner runner(threads);
  runner.For(0, n, [&](int begin, int end) {
    for (int start = begin; start < end; ++start) {
      // Greedy.
      std::vector<int> layout{start};
      LayoutPrediction current = predictor.Predict(layout);
      while (static_cast<int>(layout.size()) < k) {
        bool added = false;
        LayoutPrediction best;
        for (int c = 0; c < n; ++c) {
          if (!Compatible(layout, c, candidates, spec.min_separation_m)) continue;
          std::vector<int> trial = layout;
          trial.push_back(c);
          LayoutPrediction p = predictor.Predict(trial);
          if (!added || better(p, best)) {
            best = std::move(p);
            added = true;
          }
        }
        if (!added) break;
        current = best;
        layout = current.candidates;
      }
      // Local moves: one block for another while the layout improves; the
      // start stays, so each start gives the best layout with its mount.
      bool improved = true;
      while (improved) {
        improved = false;
        for (size_t slot = 1; slot < layout.size(); ++slot) {
          std::vector<int> rest = layout;
          rest.erase(rest.begin() + slot);
          for (int c = 0; c < n; ++c) {
            if (!Compatible(rest, c, candidates, spec.min_separation_m)) continue;
            std::vector<int> trial = rest;
            trial.insert(trial.begin() + slot, c);
            LayoutPrediction p = predictor.Predict(trial);
            if (better(p, current)) {
              current = std::move(p);
              layout = current.candidates;
              improved = true;
            }
          }
        }
      }
      current.candidates = Sorted(current.candidates);
      finals[start] = current;
      const int finished = ++done;
      if (progress) {
        std::lock_guard<std::mutex> lock(progress_mutex);
        progress(finished, n);
      }
    }
  });
  std::sort(finals.begin(), finals.end(), better);
  // Greedy matching of b's mounts to a's: the largest distance of a pair.
  auto farthest_match = [&](const std::vector<int>& a, const std::vector<int>& b) {
    std::vector<bool> used(b.size(), false);
    double worst = 0;
    for (int i : a) {
      double nearest = std::numeric_limits<double>::infinity();
      size_t pick = 0;
      for (size_t j = 0; j < b.size(); ++j) {
        if (used[j]) continue;
        const double d = (candidates[i].position_m - candidates[b[j]].position_m).norm();
        if (d < nearest) {
          nearest = d;
          pick = j;
        }
      }
      used[pick] = true;
      worst = std::max(worst, nearest);
    }
    return worst;
  };
  std::vector<LayoutPrediction> out;
  for (LayoutPrediction& p : finals) {
    if (static_cast<int>(out.size()) >= spec.top) break;
    bool distinct = true;
    for (const LayoutPrediction& listed : out) {
      if (farthest_match(listed.candidates, p.candidates) <= spec.rank_separation_m) {
        distinct = false;
        break;
      }
    }
    if (distinct) out.push_back(std::move(p));
  }
  return out;
}

}  // namespace lego
