#include "tracker/players/joint_trajectory.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <iterator>
#include <string>

#include "tracker/core/input_error.h"
#include "tracker/core/json_reader.h"
#include "tracker/core/option_check.h"
#include "tracker/core/units.h"

namespace lego {
namespace {

constexpr int kMaxOrder = 10;
constexpr int kNumBody = static_cast<int>(kBodyJoints.size());

// DC gain of one section.
double DcGain(const SecondOrderSection& s) {
  return (s.b[0] + s.b[1] + s.b[2]) / (s.a[0] + s.a[1] + s.a[2]);
}

// Direct form II transposed, in place, from state (z0, z1).
void RunSection(const SecondOrderSection& s, double z0, double z1, std::vector<double>& x) {
  const double b0 = s.b[0], b1 = s.b[1], b2 = s.b[2], a1 = s.a[1], a2 = s.a[2];
  for (double& v : x) {
    const double in = v;
    const double out = b0 * in + z0;
    z0 = b1 * in - a1 * out + z1;
    z1 = b2 * in - a2 * out;
    v = out;
  }
}

// The cascade in place, each section starting in the steady state of a
// constant input `x0` (scipy.signal.sosfilt_zi(sos) * x0).
void RunCascadeSteady(const std::vector<SecondOrderSection>& sections, double x0,
                      std::vector<double>& x) {
  double in = x0;  // the constant reaching this section
  for (const SecondOrderSection& s : sections) {
    const double out = DcGain(s) * in;
    const double z1 = s.b[2] * in - s.a[2] * out;
    const double z0 = s.b[1] * in - s.a[1] * out + z1;
    RunSection(s, z0, z1, x);
    in = out;
  }
}

}  // namespace

void JointFilterOptions::Check() const {
  const OptionCheck require("JointFilterOptions");
  require(order >= 0 && order <= kMaxOrder, "order",
          fmt::format("in [0, {}] (0: no filtering), got {}", kMaxOrder, order));
  require(std::isfinite(cutoff_hz) && cutoff_hz > 0, "cutoff_hz",
          fmt::format("finite and > 0, got {:f}", cutoff_hz));
}

void JointFilterOptions::Check(double fps) const {
  Check();
  const OptionCheck require("JointFilterOptions");
  if (!(std::isfinite(fps) && fps > 0)) {
    throw InputError("JointFilterOptions: fps",
                     fmt::format("must be finite and > 0, got {:f}", fps));
  }
  require(
      order == 0 || cutoff_hz < 0.5 * fps, "cutoff_hz",
      fmt::format("below the Nyquist frequency fps / 2 = {:f} Hz (fps {:f}), got {:f} Hz; lower "
                  "cutoff_hz (e.g. to {:f})",
                  0.5 * fps, fps, cutoff_hz, 0.3 * fps));
}

std::vector<SecondOrderSection> DesignButterworthLowPass(int order, double cutoff_hz, double fps) {
  if (order < 1 || order > kMaxOrder) {
    throw InputError("DesignButterworthLowPass: order",
                     fmt::format("must be in [1, {}], got {}", kMaxOrder, order));
  }
  if (!(std::isfinite(fps) && fps > 0) || !(cutoff_hz > 0 && cutoff_hz < 0.5 * fps)) {
    throw InputError(
        "DesignButterworthLowPass: cutoff_hz",
        fmt::format("must be in (0, fps / 2) with fps > 0, got cutoff {:f} Hz at {:f} fps",
                    cutoff_hz, fps));
  }
  // s / (2 fps) of the prewarped analog cutoff: the bilinear transform maps
  // the analog frequency 2 fps tan(pi f / fps) onto the digital f, so the
  // digital filter is -3 dB exactly at cutoff_hz.
  const double k = std::tan(kPi * cutoff_hz / fps);
  std::vector<SecondOrderSection> sections;
  // Analog prototype poles exp(i pi (2m + order + 1) / (2 order)), m = 0 ..
  // order - 1, in conjugate pairs (m, order - 1 - m); the real pole -1 when
  // the order is odd.
  for (int m = 0; m < order / 2; ++m) {
    const std::complex<double> p = std::polar(1.0, kPi * (2.0 * m + order + 1) / (2.0 * order));
    const std::complex<double> z = (1.0 + k * p) / (1.0 - k * p);  // bilinear
    SecondOrderSection s;
    s.a = {1.0, -2.0 * z.real(), std::norm(z)};
    const double g = (s.a[0] + s.a[1] + s.a[2]) / 4.0;  // unit DC gain; zeros at -1
    s.b = {g, 2.0 * g, g};
    sections.push_back(s);
  }
  if (order % 2 == 1) {
    const double z = (1.0 - k) / (1.0 + k);
    SecondOrderSection s;
    s.a = {1.0, -z, 0.0};
    const double g = (1.0 - z) / 2.0;
    s.b = {g, g, 0.0};
    sections.push_back(s);
  }
  return sections;
}

std::complex<double> FrequencyResponse(const std::vector<SecondOrderSection>& sections, double f_hz,
                                       double fps) {
  const std::complex<double> zinv = std::polar(1.0, -2.0 * kPi * f_hz / fps);
  std::complex<double> h = 1.0;
  for (const SecondOrderSection& s : sections) {
    h *= (s.b[0] + zinv * (s.b[1] + zinv * s.b[2])) / (s.a[0] + zinv * (s.a[1] + zinv * s.a[2]));
  }
  return h;
}

std::vector<double> FilterOnce(const std::vector<SecondOrderSection>& sections,
                               const std::vector<double>& x) {
  std::vector<double> y = x;
  for (const SecondOrderSection& s : sections) RunSection(s, 0, 0, y);
  return y;
}

std::vector<double> FilterForwardBackward(const std::vector<SecondOrderSection>& sections,
                                          const std::vector<double>& x) {
  const int n = static_cast<int>(x.size());
  if (n <= 1 || sections.empty()) return x;
  int order = 0;
  for (const SecondOrderSection& s : sections) order += (s.a[2] != 0 || s.b[2] != 0) ? 2 : 1;
  const int pad = std::min(3 * (order + 1), n - 1);
  // Odd extension: 2 x[0] - x[pad..1], x, 2 x[n-1] - x[n-2..n-1-pad].
  std::vector<double> ext(n + 2 * pad);
  for (int i = 0; i < pad; ++i) ext[i] = 2 * x[0] - x[pad - i];
  std::copy(x.begin(), x.end(), ext.begin() + pad);
  for (int i = 0; i < pad; ++i) ext[pad + n + i] = 2 * x[n - 1] - x[n - 2 - i];
  RunCascadeSteady(sections, ext.front(), ext);
  std::reverse(ext.begin(), ext.end());
  RunCascadeSteady(sections, ext.front(), ext);
  std::reverse(ext.begin(), ext.end());
  return std::vector<double>(ext.begin() + pad, ext.begin() + pad + n);
}

int InterpolateGaps(std::vector<double>& values, std::vector<bool>& valid) {
  const int n = static_cast<int>(values.size());
  int filled = 0;
  int last = -1;  // the last valid sample so far
  for (int i = 0; i < n; ++i) {
    if (!valid[i]) continue;
    if (last >= 0 && i - last > 1) {
      const double v0 = values[last], v1 = values[i];
      const double span = i - last;
      for (int j = last + 1; j < i; ++j) {
        const double t = (j - last) / span;
        values[j] = (1 - t) * v0 + t * v1;
        valid[j] = true;
        ++filled;
      }
    }
    last = i;
  }
  return filled;
}

JointTrajectory BuildJointTrajectory(const LocalizedTrack& track, double fps,
                                     const JointFilterOptions& options) {
  options.Check(fps);
  JointTrajectory out;
  out.fps = fps;
  const int n = static_cast<int>(track.frames.size());
  const std::vector<SecondOrderSection> sections =
      options.order > 0 ? DesignButterworthLowPass(options.order, options.cutoff_hz, fps)
                        : std::vector<SecondOrderSection>{};

  // Per joint, the valid span [begin, end) in track frame indices.
  std::array<int, kNumBody> begin{}, end{};
  std::array<std::vector<double>, kNumBody> xs, ys;
  std::array<std::vector<bool>, kNumBody> ok;
  for (int j = 0; j < kNumBody; ++j) {
    xs[j].assign(n, 0.0);
    ys[j].assign(n, 0.0);
    ok[j].assign(n, false);
  }
  // One pass over the frames (a LocalizedFrame holds a whole pose).
  for (int f = 0; f < n; ++f) {
    const LocalizedFrame& lf = track.frames[f];
    if (!lf.Found()) continue;
    for (int j = 0; j < kNumBody; ++j) {
      const Keypoint2d& k = lf.pose.joints[static_cast<int>(kBodyJoints[j])];
      if (!k.Found()) continue;
      xs[j][f] = k.px.x();
      ys[j][f] = k.px.y();
      ok[j][f] = true;
    }
  }
  int first = n, last = -1;
  for (int j = 0; j < kNumBody; ++j) {
    std::vector<bool> ok_y = ok[j];
    InterpolateGaps(xs[j], ok[j]);
    InterpolateGaps(ys[j], ok_y);
    const auto b = std::find(ok[j].begin(), ok[j].end(), true);
    begin[j] = static_cast<int>(b - ok[j].begin());
    end[j] = begin[j];
    while (end[j] < n && ok[j][end[j]]) ++end[j];
    if (begin[j] < end[j]) {
      first = std::min(first, begin[j]);
      last = std::max(last, end[j] - 1);
      if (!sections.empty()) {
        for (std::vector<double>* v : {&xs[j], &ys[j]}) {
          const std::vector<double> span(v->begin() + begin[j], v->begin() + end[j]);
          const std::vector<double> smooth = FilterForwardBackward(sections, span);
          std::copy(smooth.begin(), smooth.end(), v->begin() + begin[j]);
        }
      }
    }
  }
  if (last < first) return out;
  out.first_frame = track.frames[first].frame;
  const int count = last - first + 1;
  out.px.resize(count);
  out.valid.resize(count);
  for (int i = 0; i < count; ++i) {
    const int f = first + i;
    for (int j = 0; j < kNumBody; ++j) {
      const bool v = f >= begin[j] && f < end[j];
      out.valid[i][j] = v;
      out.px[i][j] = v ? Eigen::Vector2d(xs[j][f], ys[j][f]) : Eigen::Vector2d::Zero();
    }
  }
  return out;
}

nlohmann::json JointTrajectoryToJson(const JointTrajectory& t) {
  nlohmann::json names = nlohmann::json::array();
  for (const CocoJoint j : kBodyJoints) names.push_back(std::string(CocoJointName(j)));
  nlohmann::json frames = nlohmann::json::array();
  for (int i = 0; i < t.NumFrames(); ++i) {
    nlohmann::json joints = nlohmann::json::object();
    for (int j = 0; j < kNumBody; ++j) {
      const std::string name(CocoJointName(kBodyJoints[j]));
      joints[name] = t.valid[i][j] ? nlohmann::json::array({t.px[i][j].x(), t.px[i][j].y()})
                                   : nlohmann::json(nullptr);
    }
    frames.push_back({{"frame", t.first_frame + i}, {"joints_px", std::move(joints)}});
  }
  return {{"format", "legotracker.joint_trajectory/1"},
          {"fps", t.fps},
          {"first_frame", t.first_frame},
          {"joints", std::move(names)},
          {"frames", std::move(frames)}};
}

void WriteJointTrajectoryCsv(const std::string& path, const JointTrajectory& t) {
  std::string text = "frame";
  for (const CocoJoint j : kBodyJoints) {
    const std::string name(CocoJointName(j));
    text += "," + name + "_x," + name + "_y";
  }
  text += "\n";
  auto out = std::back_inserter(text);
  for (int i = 0; i < t.NumFrames(); ++i) {
    fmt::format_to(out, "{}", t.first_frame + i);
    for (int j = 0; j < kNumBody; ++j) {
      if (t.valid[i][j]) {
        fmt::format_to(out, ",{:.3f},{:.3f}", t.px[i][j].x(), t.px[i][j].y());
      } else {
        text += ",,";
      }
    }
    text += "\n";
  }
  WriteTextFileAtomic(path, text);
}

}  // namespace lego
