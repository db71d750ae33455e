#include "eval/tune/tune_space.h"

#include <fmt/format.h>

#include <cmath>
#include <pcg_random.hpp>

#include "tracker/core/input_error.h"
#include "tracker/core/json_reader.h"
#include "tracker/core/random_streams.h"
#include "tracker/pipeline/tracker_options.h"

namespace lego {

nlohmann::json TuneParameter::ValueAt(double u) const {
  u = std::clamp(u, 0.0, 1.0);
  if (type == Type::kChoice) {
    const size_t n = values.size();
    return values[std::min(n - 1, static_cast<size_t>(std::floor(u * n)))];
  }
  const double v = log_scale ? std::exp(std::log(min) + u * (std::log(max) - std::log(min)))
                             : min + u * (max - min);
  if (type == Type::kInt) return static_cast<int>(std::lround(v));
  return v;
}

nlohmann::json TuneSpace::OverlayAt(const std::vector<double>& unit_point) const {
  nlohmann::json out = nlohmann::json::object();
  for (size_t i = 0; i < parameters.size(); ++i) {
    out[parameters[i].Section()][parameters[i].Key()] = parameters[i].ValueAt(unit_point[i]);
  }
  return out;
}

std::vector<std::vector<double>> TuneSpace::GridPoints() const {
  std::vector<std::vector<double>> points = {{}};
  for (const TuneParameter& p : parameters) {
    std::vector<double> coords;
    if (p.type == TuneParameter::Type::kChoice) {
      const size_t n = p.values.size();
      for (size_t j = 0; j < n; ++j) coords.push_back((j + 0.5) / static_cast<double>(n));
    } else {
      for (int j = 0; j < grid_steps; ++j) coords.push_back(j / double(grid_steps - 1));
    }
    std::vector<std::vector<double>> next;
    for (const auto& prefix : points) {
      for (double c : coords) {
        next.push_back(prefix);
        next.back().push_back(c);
      }
    }
    points = std::move(next);
  }
  return points;
}

std::vector<std::vector<double>> TuneSpace::RandomPoints(int count, uint64_t seed) const {
  pcg32 rng(SplitMix64(seed), Fnv1a64("tune.random"));
  std::vector<std::vector<double>> points;
  for (int i = 0; i < count; ++i) {
    std::vector<double> p;
    for (size_t d = 0; d < parameters.size(); ++d) p.push_back(Uniform01(rng));
    points.push_back(std::move(p));
  }
  return points;
}

namespace {

TuneParameter ParseParameter(const JsonView& v) {
  v.RequireOnlyKeys({"option", "type", "min", "max", "scale", "values"});
  TuneParameter p;
  p.option = v.String("option");
  const size_t dot = p.option.find('.');
  if (dot == std::string::npos || dot == 0 || dot + 1 == p.option.size()) {
    v.Fail("option",
           "expected \"<section>.<key>\" of the tracker options, e.g. "
           "\"gbcv.confidence_threshold\"");
  }
  const std::string type = v.String("type");
  if (type == "choice") {
    p.type = TuneParameter::Type::kChoice;
    const JsonView values = v.Array("values");
    if (values.Size() < 1) v.Fail("values", "expected at least one value");
    for (size_t i = 0; i < values.Size(); ++i) p.values.push_back(values.Element(i).value());
    return p;
  }
  if (type != "real" && type != "int") {
    v.Fail("type", "expected \"real\", \"int\" or \"choice\", got \"" + type + "\"");
  }
  p.type = type == "int" ? TuneParameter::Type::kInt : TuneParameter::Type::kReal;
  p.min = v.Double("min");
  p.max = v.Double("max");
  if (!(p.max > p.min)) v.Fail("max", fmt::format("expected > min ({:g})", p.min));
  const std::string scale = v.String("scale", "linear");
  if (scale != "linear" && scale != "log") {
    v.Fail("scale", "expected \"linear\" or \"log\", got \"" + scale + "\"");
  }
  p.log_scale = scale == "log";
  if (p.log_scale && !(p.min > 0)) v.Fail("min", "expected > 0 on a log scale");
  return p;
}

}  // namespace

TuneSpace TuneSpaceFromJson(const nlohmann::json& doc, const std::string& file) {
  const JsonView root(doc, file);
  if (!doc.is_object()) root.Fail("", "expected a JSON object (legotracker.tune_space/1)");
  root.RequireFormat("legotracker.tune_space/1");
  root.RequireOnlyKeys({"format", "description", "parameters", "grid_steps", "objective"});
  TuneSpace space;
  const JsonView params = root.Array("parameters");
  if (params.Size() == 0) root.Fail("parameters", "expected at least one parameter");
  for (size_t i = 0; i < params.Size(); ++i) {
    const JsonView v = params.Element(i);
    space.parameters.push_back(ParseParameter(v));
    // The option must exist and take both ends of its range.
    for (double u : {0.0, 1.0}) {
      TuneSpace one;
      one.parameters = {space.parameters.back()};
      try {
        TrackerOptionsFromJson(one.OverlayAt({u}), v.Where("option"));
      } catch (const InputError& e) {
        throw InputError(v.Where(),
                         std::string("the option does not take this range: ") + e.what());
      }
    }
  }
  space.grid_steps = root.Int("grid_steps", 3);
  if (space.grid_steps < 2) root.Fail("grid_steps", "expected >= 2");
  const JsonView objective = root.Object("objective");
  for (auto it = objective.value().begin(); it != objective.value().end(); ++it) {
    space.objective.emplace_back(it.key(), objective.Double(it.key()));
  }
  if (space.objective.empty()) root.Fail("objective", "expected at least one weighted metric");
  return space;
}

TuneSpace ReadTuneSpace(const std::string& path) {
  return TuneSpaceFromJson(ReadJsonFile(path), path);
}

}  // namespace lego
