#pragma once

// Scenes whose play fields are distributions, and their expansion into
// concrete, reproducible scenes (the `sample` verb).
//
// A distribution node is a JSON object whose keys are exactly one of
//   {"uniform": [a, b]}                          a + (b - a) * U[0, 1), a <= b
//   {"uniform_int": [a, b]}                      an integer in [a, b], each equally likely
//                                                (integers a <= b, b - a < 2^32)
//   {"normal": [mu, sigma]}                      N(mu, sigma²), sigma >= 0
//   {"normal": [mu, sigma], "min": lo, "max": hi} the same, redrawn until in [lo, hi]
//   {"choice": [v1, v2, ...]}                    one of the values, equally likely
//   {"choice": [v1, ...], "weights": [w1, ...]}  one of the values, P(vi) ∝ wi
// Any other object (or array) is an ordinary value and is walked into. uniform
// and normal give doubles, uniform_int an integer; choice gives the chosen value as written, which
// is then expanded in turn when it contains distribution nodes.

#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>

namespace lego {

// True when `value` is itself a distribution node, by the shape of its keys
// alone (its parameters are not checked).
bool IsDistributionNode(const nlohmann::json& value);

// True when `doc` is, or contains anywhere (including inside choice values),
// a distribution node.
bool ContainsDistribution(const nlohmann::json& doc);

// The seed that concrete scene `index` sampled with `seed` gets as its "seed"
// field: an integer in [0, 2^31 - 1] (so any scene reader takes it), a pure
// function of (seed, index), different between indices with overwhelming
// probability.
uint64_t SampledSceneSeed(uint64_t seed, int index);

// Concrete scene `index` of the family described by `scene` (a JSON object
// whose "format" is "legotracker.scene/<n>"): a copy in which every
// distribution node is replaced by one draw, recursively, so the result has
// none left. "format" is kept, "seed" is set to SampledSceneSeed(seed, index),
// and "sampled_from": {"file": file, "seed": seed, "index": index} is added.
//
// Each node draws from its own PCG stream keyed by (seed, index, the node's
// JSON pointer in `scene`; a node inside a choice value is keyed by its
// pointer inside the "choice" array), so the same inputs give identical bytes,
// and adding, removing or changing a distribution in one place never changes
// the draws of the others. Nothing else (thread count, order of calls) matters.
// Only JSON is transformed: the result is not checked as a scene.
//
// Throws InputError naming `file` and the node's JSON pointer when a node's
// parameters are invalid: uniform needs two finite numbers a <= b; normal two
// finite numbers with sigma >= 0, and finite min <= max when truncated (a draw
// must land in [min, max] within 10000 tries); choice a non-empty array;
// weights an array of the same length of finite numbers >= 0 with a positive
// sum.
nlohmann::json SampleConcreteScene(const nlohmann::json& scene, uint64_t seed, int index,
                                   const std::string& file);

}  // namespace lego
