#pragma once

// The search strategies of `tune`, on the unit cube of a TuneSpace: every
// method asks the same `evaluate` (which tracks and scores a set) and keeps
// every trial, so the methods differ only in which points they ask for.

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "eval/tune/tune_space.h"

namespace lego {

enum class TuneMethod {
  kGrid,    // every grid point (TuneSpace::GridPoints), up to max_trials
  kRandom,  // max_trials seeded uniform points
  // NLopt's BOBYQA (derivative-free, bound-constrained quadratic models) from
  // `start`, at most max_trials evaluations. Integer and choice parameters are
  // searched as continuous coordinates that snap to their values, so the
  // objective is piecewise constant in them: use grid or random for those.
  kNlopt,
};
TuneMethod TuneMethodFromName(const std::string& name);  // InputError naming --method

struct TuneTrial {
  int index = 0;
  std::vector<double> point;  // in [0, 1]^d
  double objective = 0;
};

// Throws InputError for max_trials < 1; whatever `evaluate` throws.
std::vector<TuneTrial> RunTuneSearch(
    const TuneSpace& space, TuneMethod method, int max_trials, uint64_t seed,
    const std::vector<double>& start,
    const std::function<double(const std::vector<double>&)>& evaluate);

}  // namespace lego
