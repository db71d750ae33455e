#include "sim/scene/scene_sampling.h"

#include <fmt/format.h>

#include <cmath>
#include <initializer_list>
#include <pcg_random.hpp>
#include <string>
#include <vector>

#include "tracker/core/input_error.h"
#include "tracker/core/json_reader.h"
#include "tracker/core/random_streams.h"

namespace lego {
namespace {

using nlohmann::json;

// Purpose keys, so the streams of node draws and of the per-scene seeds never
// coincide.
constexpr uint64_t kNodeDrawPurpose = 0x6e6f64652d647261ull;   // "node-dra"
constexpr uint64_t kSceneSeedPurpose = 0x7363656e652d7365ull;  // "scene-se"
constexpr int kMaxTruncationTries = 10000;

uint64_t IndexKey(int index) { return static_cast<uint64_t>(static_cast<int64_t>(index)); }

// The stream of the node at JSON pointer `path` of concrete scene `index`.
pcg32 NodeStream(uint64_t seed, int index, const std::string& path) {
  const uint64_t path_hash = Fnv1a64(path);
  const uint64_t key =
      SplitMix64(SplitMix64(SplitMix64(seed ^ kNodeDrawPurpose) ^ IndexKey(index)) ^ path_hash);
  return pcg32(key, SplitMix64(path_hash));
}

std::string EscapePointerToken(const std::string& key) {
  std::string out;
  for (char c : key) {
    if (c == '~') {
      out += "~0";
    } else if (c == '/') {
      out += "~1";
    } else {
      out += c;
    }
  }
  return out;
}

bool HasExactlyKeys(const json& value, std::initializer_list<const char*> keys) {
  if (!value.is_object() || value.size() != keys.size()) return false;
  for (const char* k : keys) {
    if (!value.contains(k)) return false;
  }
  return true;
}

enum class Kind { kUniform, kUniformInt, kNormal, kChoice };

// A validated distribution node.
struct Distribution {
  Kind kind = Kind::kUniform;
  double a = 0, b = 0;          // uniform [a, b]; uniform_int [a, b]; normal (mu, sigma)
  bool truncated = false;       // normal only
  double lo = 0, hi = 0;        // truncation bounds
  std::vector<double> weights;  // choice; empty: equally likely
};

const char* TypeName(const json& j) {
  if (j.is_null()) return "null";
  if (j.is_boolean()) return "a boolean";
  if (j.is_number()) return "a number";
  if (j.is_string()) return "a string";
  if (j.is_array()) return "an array";
  return "an object";
}

double FiniteNumber(const JsonView& node, const std::string& key, const json& j,
                    const std::string& expected) {
  if (!j.is_number()) node.Fail(key, expected + ", got " + TypeName(j));
  const double v = j.get<double>();
  if (!std::isfinite(v)) node.Fail(key, expected + ", got a non-finite number");
  return v;
}

// Two finite numbers at node[key].
void NumberPair(const JsonView& node, const std::string& key, const std::string& expected,
                double* first, double* second) {
  const json& j = node.value().at(key);
  if (!j.is_array() || j.size() != 2) {
    node.Fail(key, "expected " + expected + ", got " +
                       (j.is_array() ? fmt::format("an array of {}", j.size()) : TypeName(j)));
  }
  *first = FiniteNumber(node, key + "/0", j[0], "expected a finite number");
  *second = FiniteNumber(node, key + "/1", j[1], "expected a finite number");
}

// Checks a node IsDistributionNode() accepted and returns its parameters.
Distribution ParseDistribution(const json& value, const std::string& file,
                               const std::string& path) {
  const JsonView node(value, file, path);
  Distribution d;
  if (value.contains("uniform")) {
    d.kind = Kind::kUniform;
    NumberPair(node, "uniform", "[a, b], two finite numbers", &d.a, &d.b);
    if (!(d.a <= d.b)) {
      node.Fail("uniform", "expected [a, b] with a <= b, got " + value["uniform"].dump());
    }
  } else if (value.contains("uniform_int")) {
    d.kind = Kind::kUniformInt;
    const std::string expected = "[a, b], two integers with a <= b and b - a < 2^32";
    const json& j = value["uniform_int"];
    if (!j.is_array() || j.size() != 2 || !j[0].is_number_integer() || !j[1].is_number_integer()) {
      node.Fail("uniform_int", "expected " + expected + ", got " + j.dump());
    }
    const int64_t lo = j[0].get<int64_t>(), hi = j[1].get<int64_t>();
    if (!(lo <= hi) || hi - lo >= (int64_t{1} << 32)) {
      node.Fail("uniform_int", "expected " + expected + ", got " + j.dump());
    }
    d.a = static_cast<double>(lo);
    d.b = static_cast<double>(hi);
  } else if (value.contains("normal")) {
    d.kind = Kind::kNormal;
    NumberPair(node, "normal", "[mu, sigma], two finite numbers", &d.a, &d.b);
    if (d.b < 0) {
      node.Fail("normal", "expected [mu, sigma] with sigma >= 0, got " + value["normal"].dump());
    }
    if (value.contains("min")) {
      d.truncated = true;
      d.lo = FiniteNumber(node, "min", value["min"], "expected a finite number");
      d.hi = FiniteNumber(node, "max", value["max"], "expected a finite number");
      if (!(d.lo <= d.hi)) {
        node.Fail("max",
                  "expected max >= min (" + value["min"].dump() + "), got " + value["max"].dump());
      }
    }
  } else {
    d.kind = Kind::kChoice;
    const json& choice = value["choice"];
    if (!choice.is_array() || choice.empty()) {
      node.Fail("choice", std::string("expected a non-empty array of values, got ") +
                              (choice.is_array() ? "an empty array" : TypeName(choice)));
    }
    if (value.contains("weights")) {
      const json& w = value["weights"];
      if (!w.is_array() || w.size() != choice.size()) {
        node.Fail("weights", fmt::format("expected an array of {} numbers (one per choice), got {}",
                                         choice.size(),
                                         w.is_array() ? fmt::format("an array of {}", w.size())
                                                      : std::string(TypeName(w))));
      }
      double sum = 0;
      for (size_t i = 0; i < w.size(); ++i) {
        const std::string key = fmt::format("weights/{}", i);
        const double wi = FiniteNumber(node, key, w[i], "expected a finite number >= 0");
        if (wi < 0) node.Fail(key, "expected a finite number >= 0, got " + w[i].dump());
        d.weights.push_back(wi);
        sum += wi;
      }
      if (!(sum > 0) || !std::isfinite(sum)) {
        node.Fail("weights", "expected weights with a positive, finite sum");
      }
    }
  }
  return d;
}

// Checks every distribution node of `value`, including those inside every
// choice value, so a bad node fails for every index and not only for the
// indices that happen to choose it.
void Validate(const json& value, const std::string& file, const std::string& path) {
  if (IsDistributionNode(value)) {
    ParseDistribution(value, file, path);
    if (value.contains("choice")) {
      const json& choice = value["choice"];
      for (size_t i = 0; i < choice.size(); ++i) {
        Validate(choice[i], file, fmt::format("{}/choice/{}", path, i));
      }
    }
  } else if (value.is_object()) {
    for (const auto& [key, child] : value.items()) {
      Validate(child, file, path + "/" + EscapePointerToken(key));
    }
  } else if (value.is_array()) {
    for (size_t i = 0; i < value.size(); ++i) {
      Validate(value[i], file, fmt::format("{}/{}", path, i));
    }
  }
}

struct Sampler {
  uint64_t seed;
  int index;
  const std::string& file;

  json Walk(const json& value, const std::string& path) const {
    if (IsDistributionNode(value)) return Draw(value, path);
    if (value.is_object()) {
      json out = json::object();
      for (const auto& [key, child] : value.items()) {
        out[key] = Walk(child, path + "/" + EscapePointerToken(key));
      }
      return out;
    }
    if (value.is_array()) {
      json out = json::array();
      for (size_t i = 0; i < value.size(); ++i) {
        out.push_back(Walk(value[i], fmt::format("{}/{}", path, i)));
      }
      return out;
    }
    return value;
  }

  json Draw(const json& value, const std::string& path) const {
    const Distribution d = ParseDistribution(value, file, path);
    pcg32 rng = NodeStream(seed, index, path);
    switch (d.kind) {
      case Kind::kUniform:
        return d.a == d.b ? d.a : d.a + (d.b - d.a) * Uniform01(rng);
      case Kind::kUniformInt: {
        const int64_t lo = value["uniform_int"][0].get<int64_t>();
        const int64_t hi = value["uniform_int"][1].get<int64_t>();
        const uint64_t span = static_cast<uint64_t>(hi - lo) + 1;  // in [1, 2^32]
        // Rejection sampling on 32-bit words: every integer exactly equally likely.
        const uint64_t limit = (uint64_t{1} << 32) - ((uint64_t{1} << 32) % span);
        uint64_t r = rng();
        while (r >= limit) r = rng();
        return lo + static_cast<int64_t>(r % span);
      }
      case Kind::kNormal: {
        if (!d.truncated) return d.a + d.b * StandardNormal(rng);
        for (int t = 0; t < kMaxTruncationTries; ++t) {
          const double x = d.a + d.b * StandardNormal(rng);
          if (x >= d.lo && x <= d.hi) return x;
          if (d.b == 0) break;  // every draw is mu
        }
        throw InputError(file + ":" + path,
                         fmt::format("no draw of normal {} fell in [min, max] = [{}, {}] in {} "
                                     "tries; expected bounds that hold a fair share of the "
                                     "distribution",
                                     value["normal"].dump(), value["min"].dump(),
                                     value["max"].dump(), kMaxTruncationTries));
      }
      case Kind::kChoice: {
        const json& choice = value["choice"];
        size_t k = 0;
        if (d.weights.empty()) {
          k = rng(static_cast<uint32_t>(choice.size()));
        } else {
          double total = 0;
          for (double w : d.weights) total += w;
          const double x = Uniform01(rng) * total;
          double cumulative = 0;
          k = choice.size();
          size_t last_positive = 0;
          for (size_t i = 0; i < d.weights.size(); ++i) {
            if (d.weights[i] > 0) last_positive = i;
            cumulative += d.weights[i];
            if (k == choice.size() && d.weights[i] > 0 && x < cumulative) k = i;
          }
          if (k == choice.size()) k = last_positive;  // rounding at the top end
        }
        return Walk(choice[k], fmt::format("{}/choice/{}", path, k));
      }
    }
    return value;  // unreachable
  }
};

}  // namespace

bool IsDistributionNode(const json& value) {
  return HasExactlyKeys(value, {"uniform"}) || HasExactlyKeys(value, {"uniform_int"}) ||
         HasExactlyKeys(value, {"normal"}) || HasExactlyKeys(value, {"normal", "min", "max"}) ||
         HasExactlyKeys(value, {"choice"}) || HasExactlyKeys(value, {"choice", "weights"});
}

bool ContainsDistribution(const json& doc) {
  if (IsDistributionNode(doc)) return true;
  if (doc.is_object() || doc.is_array()) {
    for (const auto& child : doc) {
      if (ContainsDistribution(child)) return true;
    }
  }
  return false;
}

uint64_t SampledSceneSeed(uint64_t seed, int index) {
  return SplitMix64(SplitMix64(seed ^ kSceneSeedPurpose) ^ IndexKey(index)) >> 33;
}

json SampleConcreteScene(const json& scene, uint64_t seed, int index, const std::string& file) {
  if (!scene.is_object()) {
    throw InputError(file + ":/", std::string("expected a scene object, got ") + TypeName(scene));
  }
  const JsonView root(scene, file);
  const std::string format = root.String("format");
  if (format.rfind("legotracker.scene/", 0) != 0) {
    root.Fail("format", "expected \"legotracker.scene/<version>\", got \"" + format + "\"");
  }
  Validate(scene, file, "");
  json out = Sampler{seed, index, file}.Walk(scene, "");
  out["format"] = format;
  out["seed"] = SampledSceneSeed(seed, index);
  out["sampled_from"] = {{"file", file}, {"seed", seed}, {"index", index}};
  return out;
}

}  // namespace lego
