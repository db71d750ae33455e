#pragma once

#include <functional>
#include <vector>

#include "eval/place/layout_prediction.h"
#include "eval/place/placement_spec.h"

namespace lego {

// True when layout a ranks before b: feasible layouts first, by objective;
// then the infeasible, by fit share (higher first) and then the objective's
// metric; ties by the candidate indices, so the order is total.
bool RanksBefore(const LayoutPrediction& a, const LayoutPrediction& b,
                 PlacementObjective objective);

// Greedy, then local moves: from every candidate as the first block, adds
// the block that ranks the layout best until there are spec.blocks, then
// replaces one of the added blocks at a time by any other candidate while
// that improves the layout: the best layout found with each mount. Mounts of
// one layout keep spec.min_separation_m apart. Returns those layouts best
// first, at most spec.top, each listed only when some block of it lies more
// than spec.rank_separation_m from its match in every better one (mounts
// matched greedily), so the list shows alternatives, not the best one's
// neighbours. Deterministic whatever `threads` is; `progress` gets (starts
// done, starts).
std::vector<LayoutPrediction> SearchLayouts(const PlacementSpec& spec,
                                            const std::vector<PlacementCandidate>& candidates,
                                            const LayoutPredictor& predictor, int threads,
                                            const std::function<void(int, int)>& progress = {});

}  // namespace lego
