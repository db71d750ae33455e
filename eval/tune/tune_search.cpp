#include "eval/tune/tune_search.h"

#include <spdlog/spdlog.h>

#include <exception>
#include <nlopt.hpp>

#include "tracker/core/input_error.h"

namespace lego {

TuneMethod TuneMethodFromName(const std::string& name) {
  if (name == "grid") return TuneMethod::kGrid;
  if (name == "random") return TuneMethod::kRandom;
  if (name == "nlopt") return TuneMethod::kNlopt;
  throw InputError("--method", "expected grid, random or nlopt, got \"" + name + "\"");
}

namespace {

struct NloptContext {
  const std::function<double(const std::vector<double>&)>* evaluate;
  std::vector<TuneTrial>* trials;
  int max_trials;
  std::exception_ptr error;
};

double NloptObjective(const std::vector<double>& x, std::vector<double>& /*grad*/, void* data) {
  auto* c = static_cast<NloptContext*>(data);
  if (static_cast<int>(c->trials->size()) >= c->max_trials) throw nlopt::forced_stop();
  try {
    const double value = (*c->evaluate)(x);
    c->trials->push_back({static_cast<int>(c->trials->size()), x, value});
    return value;
  } catch (...) {
    c->error = std::current_exception();
    throw nlopt::forced_stop();
  }
}

}  // namespace

std::vector<TuneTrial> RunTuneSearch(
    const TuneSpace& space, TuneMethod method, int max_trials, uint64_t seed,
    const std::vector<double>& start,
    const std::function<double(const std::vector<double>&)>& evaluate) {
  if (max_trials < 1) throw InputError("--trials", "expected at least 1 trial");
  std::vector<TuneTrial> trials;
  if (method != TuneMethod::kNlopt) {
    std::vector<std::vector<double>> points =
        method == TuneMethod::kGrid ? space.GridPoints() : space.RandomPoints(max_trials, seed);
    if (static_cast<int>(points.size()) > max_trials) {
      spdlog::warn("tune: the grid has {} points; evaluating the first {} (--trials)",
                   points.size(), max_trials);
      points.resize(max_trials);
    }
    for (const auto& p : points) {
      trials.push_back({static_cast<int>(trials.size()), p, evaluate(p)});
    }
    return trials;
  }
  const unsigned d = static_cast<unsigned>(space.parameters.size());
  // BOBYQA needs at least two dimensions' worth of interpolation points;
  // with one parameter, NLopt's Sbplx (a Nelder-Mead variant) serves.
  nlopt::opt opt(d >= 2 ? nlopt::LN_BOBYQA : nlopt::LN_SBPLX, d);
  opt.set_lower_bounds(std::vector<double>(d, 0.0));
  opt.set_upper_bounds(std::vector<double>(d, 1.0));
  NloptContext context{&evaluate, &trials, max_trials, nullptr};
  opt.set_max_objective(NloptObjective, &context);
  opt.set_maxeval(max_trials);
  opt.set_xtol_abs(1e-4);
  opt.set_initial_step(0.25);
  std::vector<double> x = start;
  double best = 0;
  try {
    opt.optimize(x, best);
  } catch (const nlopt::forced_stop&) {
    // The trial budget was reached or evaluate failed (rethrown below).
  } catch (const nlopt::roundoff_limited&) {
    // Converged as far as floating point allows: the trials stand.
  }
  if (context.error) std::rethrow_exception(context.error);
  return trials;
}

}  // namespace lego
