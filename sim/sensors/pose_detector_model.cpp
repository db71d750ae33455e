#include "sim/sensors/pose_detector_model.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <optional>
#include <string>
#include <utility>

#include "sim/sensors/detector_common.h"
#include "tracker/core/input_error.h"

namespace lego {
namespace {

using detector_internal::BlurFactor;
using detector_internal::BlurLengthPx;
using detector_internal::StandardNormal;
using detector_internal::Stream;
using detector_internal::Uniform;
using detector_internal::Uniform01;
using detector_internal::UniformIndex;

// Purpose keys: the streams of different kinds of draws never coincide.
constexpr uint64_t kJointPurpose = 0x706f73652d6a6e74ull;    // "pose-jnt"
constexpr uint64_t kMergePurpose = 0x706f73652d6d7267ull;    // "pose-mrg"
constexpr uint64_t kOrderPurpose = 0x706f73652d6f7264ull;    // "pose-ord"
constexpr uint64_t kSpectatorPlace = 0x706f73652d73706cull;  // "pose-spl"
constexpr uint64_t kSpectatorFrame = 0x706f73652d737066ull;  // "pose-spf"

// An upright figure facing the camera, joint (x, y) in units of its height:
// x from the box's vertical centre line (the person's right on image left),
// y down from the top of the head. COCO-18 order.
constexpr std::array<std::array<double, 2>, kNumCocoJoints> kSpectatorTemplate = {{
    {0.00, 0.06},  // nose
    {0.00, 0.17},  // neck
    {-0.11, 0.18},
    {-0.14, 0.33},
    {-0.15, 0.46},  // right shoulder, elbow, wrist
    {0.11, 0.18},
    {0.14, 0.33},
    {0.15, 0.46},  // left shoulder, elbow, wrist
    {-0.07, 0.52},
    {-0.08, 0.73},
    {-0.08, 0.95},  // right hip, knee, ankle
    {0.07, 0.52},
    {0.08, 0.73},
    {0.08, 0.95},  // left hip, knee, ankle
    {-0.02, 0.04},
    {0.02, 0.04},  // eyes
    {-0.05, 0.05},
    {0.05, 0.05},  // ears
}};

// The stream key of true person `index` with role `role` (stable over the
// frames of a block).
uint64_t PersonKey(const std::string& role, size_t index) {
  return SplitMix64(Fnv1a64(role) ^ SplitMix64(static_cast<uint64_t>(index)));
}

uint64_t JointKey(uint64_t person_key, int joint) {
  return SplitMix64(person_key ^ (0x100u + static_cast<uint64_t>(joint)));
}

// The same true person in a neighbouring frame, if it exists there.
const PersonFrameTruth* SamePerson(const BlockTruth& block, int frame, size_t index,
                                   const std::string& role) {
  if (frame < 0 || frame >= static_cast<int>(block.frames.size())) return nullptr;
  const auto& people = block.frames[frame].people;
  if (index < people.size() && people[index].role == role) return &people[index];
  return nullptr;
}

std::optional<Eigen::Vector2d> JointPx(const PersonFrameTruth* p, int j) {
  if (p == nullptr) return std::nullopt;
  return p->joints_px[j];
}

Eigen::Vector2d ClampToImage(const Eigen::Vector2d& px, const Camera& cam) {
  return {std::clamp(px.x(), -0.5, cam.width - 0.5), std::clamp(px.y(), -0.5, cam.height - 0.5)};
}

int CountFound(const PersonPose& p) {
  int n = 0;
  for (const Keypoint2d& k : p.joints) n += k.Found() ? 1 : 0;
  return n;
}

struct Candidate {
  PersonPose pose;
  PixelBox truth_box;
  uint64_t key = 0;
};

// One true person as the estimator sees it in `frame`.
PersonPose SimulatePerson(const BlockTruth& block, int frame, size_t index, const Camera& cam,
                          const PoseDetectorOptions& o, uint64_t seed) {
  const PersonFrameTruth& truth = block.frames[frame].people[index];
  const PersonFrameTruth* prev = SamePerson(block, frame - 1, index, truth.role);
  const PersonFrameTruth* next = SamePerson(block, frame + 1, index, truth.role);
  const uint64_t person_key = PersonKey(truth.role, index);
  PersonPose pose;
  for (int j = 0; j < kNumCocoJoints; ++j) {
    pcg32 rng = Stream(seed, kJointPurpose, block.name, frame, JointKey(person_key, j));
    // Always the same draws in the same order, whatever the outcome.
    const double u_miss = Uniform01(rng);
    const double nx = StandardNormal(rng), ny = StandardNormal(rng);
    const double nc = StandardNormal(rng);
    const Eigen::Vector2d& px = truth.joints_px[j];
    if (!truth.in_image[j] || !px.allFinite()) continue;
    const double blur_px =
        BlurLengthPx(JointPx(prev, j), px, JointPx(next, j), cam.fps, cam.shutter_s);
    const bool occluded = truth.occluded[j];
    const double p_base = occluded ? std::max(o.miss_probability[j], o.occluded_miss_probability)
                                   : o.miss_probability[j];
    const double p_miss = 1.0 - (1.0 - p_base) * BlurFactor(blur_px, o.blur_scale_px);
    if (u_miss < p_miss) continue;
    const double sigma = std::hypot(o.noise_sigma_px, o.blur_noise_fraction * blur_px);
    Keypoint2d& k = pose.joints[j];
    k.px = ClampToImage(px + sigma * Eigen::Vector2d(nx, ny), cam);
    const double c = o.confidence_sharp * BlurFactor(blur_px, o.confidence_blur_scale_px) *
                         (occluded ? o.occluded_confidence_factor : 1.0) +
                     o.confidence_sigma * nc;
    k.confidence = std::clamp(c, o.confidence_min, 1.0);
  }
  return pose;
}

// Merges overlapping true people (see PoseDetectorOptions); returns the list
// with each merged pair replaced by one person at the first one's place.
std::vector<PersonPose> MergePeople(std::vector<Candidate> people, const std::string& block_name,
                                    int frame, const PoseDetectorOptions& o, uint64_t seed) {
  struct Pair {
    double iou;
    size_t a, b;
  };
  std::vector<Pair> pairs;
  if (o.merge_probability > 0) {
    for (size_t a = 0; a < people.size(); ++a) {
      for (size_t b = a + 1; b < people.size(); ++b) {
        const double iou = IntersectionOverUnion(people[a].truth_box, people[b].truth_box);
        if (iou > o.merge_iou_threshold) pairs.push_back({iou, a, b});
      }
    }
  }
  std::stable_sort(pairs.begin(), pairs.end(),
                   [](const Pair& x, const Pair& y) { return x.iou > y.iou; });
  std::vector<bool> gone(people.size(), false), merged(people.size(), false);
  for (const Pair& pair : pairs) {
    if (merged[pair.a] || merged[pair.b]) continue;
    pcg32 rng = Stream(seed, kMergePurpose, block_name, frame,
                       SplitMix64(people[pair.a].key ^ SplitMix64(people[pair.b].key)));
    const double u = Uniform01(rng);
    std::array<bool, kNumCocoJoints> from_a{};
    for (int j = 0; j < kNumCocoJoints; ++j) from_a[j] = Uniform01(rng) < 0.5;
    if (u >= o.merge_probability) continue;
    PersonPose& out = people[pair.a].pose;
    const PersonPose& other = people[pair.b].pose;
    for (int j = 0; j < kNumCocoJoints; ++j) {
      const Keypoint2d& ka = out.joints[j];
      const Keypoint2d& kb = other.joints[j];
      const bool take_a = ka.Found() && (from_a[j] || !kb.Found());
      out.joints[j] = take_a ? ka : kb;
    }
    merged[pair.a] = merged[pair.b] = true;
    gone[pair.b] = true;
  }
  std::vector<PersonPose> out;
  for (size_t i = 0; i < people.size(); ++i) {
    if (!gone[i]) out.push_back(std::move(people[i].pose));
  }
  return out;
}

// Spectator `s` of the block as reported in `frame`, or nullopt when absent.
std::optional<PersonPose> SimulateSpectator(const std::string& block_name, int frame, int s,
                                            const Camera& cam, const PoseDetectorOptions& o,
                                            uint64_t seed) {
  pcg32 place = Stream(seed, kSpectatorPlace, block_name, -1, static_cast<uint64_t>(s));
  const double cx = Uniform(place, -0.5, cam.width - 0.5);
  const double cy =
      Uniform(place, o.spectator_band_top, o.spectator_band_bottom) * cam.height - 0.5;
  const double h = Uniform(place, o.spectator_min_height, o.spectator_max_height) * cam.height;
  pcg32 rng = Stream(seed, kSpectatorFrame, block_name, frame, static_cast<uint64_t>(s));
  const bool present = Uniform01(rng) < o.spectator_presence;
  PersonPose pose;
  for (int j = 0; j < kNumCocoJoints; ++j) {
    const double u_miss = Uniform01(rng);
    const double nx = StandardNormal(rng), ny = StandardNormal(rng);
    const double nc = StandardNormal(rng);
    const Eigen::Vector2d px(cx + h * kSpectatorTemplate[j][0],
                             cy + h * (kSpectatorTemplate[j][1] - 0.5));
    if (!cam.InImage(px) || u_miss < o.spectator_joint_miss_probability) continue;
    Keypoint2d& k = pose.joints[j];
    k.px = ClampToImage(px + o.noise_sigma_px * Eigen::Vector2d(nx, ny), cam);
    k.confidence =
        std::clamp(o.confidence_sharp * o.spectator_confidence_factor + o.confidence_sigma * nc,
                   o.confidence_min, 1.0);
  }
  if (!present) return std::nullopt;
  return pose;
}

}  // namespace

PoseFrame SimulatePoseFrame(const BlockTruth& block, int frame, const Camera& camera,
                            const PoseDetectorOptions& options, uint64_t seed) {
  options.Check();
  if (frame < 0 || frame >= static_cast<int>(block.frames.size())) {
    throw InputError("SimulatePoseFrame.frame",
                     fmt::format("must be in [0, {}) (got {})", block.frames.size(), frame));
  }
  const FrameTruth& truth = block.frames[frame];
  std::vector<Candidate> candidates;
  for (size_t k = 0; k < truth.people.size(); ++k) {
    Candidate c;
    c.pose = SimulatePerson(block, frame, k, camera, options, seed);
    if (CountFound(c.pose) == 0) continue;
    const auto& b = truth.people[k].box_px;
    c.truth_box = {b[0], b[1], b[2], b[3]};
    c.key = PersonKey(truth.people[k].role, k);
    candidates.push_back(std::move(c));
  }
  PoseFrame out;
  out.frame = frame;
  for (PersonPose& p : MergePeople(std::move(candidates), block.name, frame, options, seed)) {
    if (CountFound(p) >= options.min_joints_per_person) out.people.push_back(std::move(p));
  }
  for (int s = 0; s < options.spectator_count; ++s) {
    auto p = SimulateSpectator(block.name, frame, s, camera, options, seed);
    if (p && CountFound(*p) >= options.min_joints_per_person) out.people.push_back(std::move(*p));
  }
  if (options.shuffle_people && out.people.size() > 1) {
    pcg32 rng = Stream(seed, kOrderPurpose, block.name, frame, 0);
    for (size_t i = out.people.size() - 1; i > 0; --i) {
      std::swap(out.people[i], out.people[UniformIndex(rng, static_cast<uint32_t>(i + 1))]);
    }
  }
  return out;
}

std::vector<PoseFrame> SimulatePoseDetector(const BlockTruth& block, const Camera& camera,
                                            const PoseDetectorOptions& options, uint64_t seed) {
  options.Check();
  std::vector<PoseFrame> out;
  out.reserve(block.frames.size());
  for (int i = 0; i < static_cast<int>(block.frames.size()); ++i) {
    out.push_back(SimulatePoseFrame(block, i, camera, options, seed));
  }
  return out;
}

}  // namespace lego
