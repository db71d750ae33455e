#include "tracker/players/joint_trajectory.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>

#include "tests/support/test_util.h"
#include "tracker/core/input_error.h"
#include "tracker/core/random_streams.h"
#include "tracker/core/units.h"

namespace lego {
namespace {

using ::lego::testing::InputErrorText;
using ::lego::testing::TempDir;
using ::testing::HasSubstr;

// Amplitude and phase (rad, relative to sin) of the component at f_hz,
// least-squares over samples [from, to) (an integer number of periods, so sin
// and cos are orthogonal there).
struct Tone {
  double amplitude;
  double phase;
};
Tone MeasureTone(const std::vector<double>& y, double f_hz, double fps, int from, int to) {
  double ss = 0, sc = 0;
  for (int i = from; i < to; ++i) {
    const double w = 2 * kPi * f_hz * i / fps;
    ss += y[i] * std::sin(w);
    sc += y[i] * std::cos(w);
  }
  const double n = to - from;
  const double a = 2 * ss / n, b = 2 * sc / n;  // y ~ a sin + b cos
  return {std::hypot(a, b), std::atan2(b, a)};
}

std::vector<double> Sine(double f_hz, double fps, int n) {
  std::vector<double> x(n);
  for (int i = 0; i < n; ++i) x[i] = std::sin(2 * kPi * f_hz * i / fps);
  return x;
}

// |H(f)| of the digital Butterworth: the analog magnitude at the prewarped
// frequency, 1 / sqrt(1 + (tan(pi f / fps) / tan(pi fc / fps))^(2n)).
double ButterworthGain(int order, double f, double fc, double fps) {
  const double r = std::tan(kPi * f / fps) / std::tan(kPi * fc / fps);
  return 1 / std::sqrt(1 + std::pow(r, 2 * order));
}

TEST(JointFilterOptions, CheckNamesTheField) {
  JointFilterOptions o;
  EXPECT_NO_THROW(o.Check());
  EXPECT_NO_THROW(o.Check(30));  // 10 Hz < 15 Hz
  EXPECT_THAT(InputErrorText([&] { o.Check(20); }),
              HasSubstr("JointFilterOptions.cutoff_hz: must be below the Nyquist frequency "
                        "fps / 2 = 10.000000 Hz"));
  EXPECT_THAT(InputErrorText([&] { o.Check(0); }), HasSubstr("JointFilterOptions: fps"));
  o.cutoff_hz = 59.9;
  EXPECT_NO_THROW(o.Check(120));
  o.cutoff_hz = 60;
  EXPECT_THAT(InputErrorText([&] { o.Check(120); }), HasSubstr("cutoff_hz"));
  o = {};
  o.order = 11;
  EXPECT_THAT(InputErrorText([&] { o.Check(); }),
              HasSubstr("JointFilterOptions.order: must be in [0, 10]"));
  o.order = -1;
  EXPECT_THAT(InputErrorText([&] { o.Check(); }), HasSubstr("JointFilterOptions.order"));
  o = {};
  o.cutoff_hz = 0;
  EXPECT_THAT(InputErrorText([&] { o.Check(); }), HasSubstr("JointFilterOptions.cutoff_hz"));
  o.cutoff_hz = std::nan("");
  EXPECT_THAT(InputErrorText([&] { o.Check(); }), HasSubstr("JointFilterOptions.cutoff_hz"));
  // Order 0 filters nothing: any cutoff will do.
  o = {};
  o.order = 0;
  EXPECT_NO_THROW(o.Check(10));
}

TEST(Butterworth, DesignRejectsBadArguments) {
  EXPECT_THAT(InputErrorText([] { DesignButterworthLowPass(0, 10, 120); }), HasSubstr("order"));
  EXPECT_THAT(InputErrorText([] { DesignButterworthLowPass(2, 60, 120); }), HasSubstr("cutoff_hz"));
  EXPECT_THAT(InputErrorText([] { DesignButterworthLowPass(2, 0, 120); }), HasSubstr("cutoff_hz"));
}

TEST(Butterworth, ResponseIsTheAnalyticButterworthMagnitude) {
  for (int order = 1; order <= 10; ++order) {
    for (const auto& [fc, fps] :
         {std::pair{10.0, 120.0}, {10.0, 30.0}, {1.0, 240.0}, {6.0, 59.94}}) {
      SCOPED_TRACE(std::to_string(order) + " " + std::to_string(fc) + " " + std::to_string(fps));
      const auto sos = DesignButterworthLowPass(order, fc, fps);
      EXPECT_EQ(sos.size(), static_cast<size_t>((order + 1) / 2));
      EXPECT_NEAR(std::abs(FrequencyResponse(sos, 0, fps)), 1, 1e-12);
      EXPECT_NEAR(std::abs(FrequencyResponse(sos, fc, fps)), 1 / std::sqrt(2.0), 1e-12);
      EXPECT_NEAR(std::abs(FrequencyResponse(sos, 0.5 * fps, fps)), 0, 1e-9);
      for (double f : {0.3 * fc, 0.9 * fc, 1.5 * fc, 0.45 * fps}) {
        EXPECT_NEAR(std::abs(FrequencyResponse(sos, f, fps)), ButterworthGain(order, f, fc, fps),
                    1e-12)
            << f;
      }
      // Stable: every pole inside the unit circle (|a2| < 1, |a1| < 1 + a2).
      for (const auto& s : sos) {
        EXPECT_LT(std::abs(s.a[2]), 1);
        EXPECT_LT(std::abs(s.a[1]), 1 + s.a[2]);
      }
    }
  }
}

// The brief's -3 dB test, measured on a filtered sinusoid at the cutoff: one
// causal pass has gain |H(fc)| = 1/sqrt(2) (-3 dB) and a phase lag; the
// forward-backward filter applies H and its mirror, so its gain is
// |H(fc)|^2 = 1/2 (-6 dB) with zero phase.
TEST(Butterworth, MeasuredGainAtCutoffIsMinus3dBPerPass) {
  const double fps = 120, fc = 10;  // 12 samples a period
  for (int order : {2, 5}) {
    SCOPED_TRACE(order);
    const auto sos = DesignButterworthLowPass(order, fc, fps);
    const std::vector<double> x = Sine(fc, fps, 24000);
    // Skip the start-up transient (and for filtfilt both ends) of ~100 samples.
    const Tone once = MeasureTone(FilterOnce(sos, x), fc, fps, 1200, 22800);
    EXPECT_NEAR(once.amplitude, 1 / std::sqrt(2.0), 1e-3);
    // A causal pass lags, by order * 45 deg at fc (that of the analog
    // prototype at its cutoff).
    EXPECT_NEAR(std::remainder(once.phase + order * kPi / 4, 2 * kPi), 0, 1e-3);
    const Tone both = MeasureTone(FilterForwardBackward(sos, x), fc, fps, 1200, 22800);
    EXPECT_NEAR(both.amplitude, 0.5, 1e-3);
    EXPECT_NEAR(both.phase, 0, 1e-3);
  }
}

TEST(Butterworth, FiveTimesCutoffIsAttenuatedBelowTheAnalyticBound) {
  // At 5 fc the analog Butterworth passes 1 / sqrt(1 + 5^(2n)) per pass; the
  // bilinear transform's frequency warping only steepens the digital filter,
  // so forward-backward must stay below 1 / (1 + 5^(2n)), and match the
  // prewarped value |H(5 fc)|^2.
  const double fps = 120, fc = 5;  // 5 fc = 25 Hz < 60 Hz
  for (int order : {1, 2, 5}) {
    SCOPED_TRACE(order);
    const auto sos = DesignButterworthLowPass(order, fc, fps);
    const std::vector<double> x = Sine(5 * fc, fps, 9600);
    const Tone t = MeasureTone(FilterForwardBackward(sos, x), 5 * fc, fps, 2400, 7200);
    const double analog_bound = 1 / (1 + std::pow(5.0, 2 * order));
    EXPECT_LT(t.amplitude, analog_bound);
    const double digital = std::pow(ButterworthGain(order, 5 * fc, fc, fps), 2);
    EXPECT_NEAR(t.amplitude, digital, 0.02 * digital);
  }
}

// Reference outputs of SciPy 1.10.1 for x[i] = sin(0.3 i) + 0.05 i^1.5 (+3
// at i = 7, 8), i = 0..39:
//   sos = scipy.signal.butter(5, 10, fs=120, output="sos")
//   sosfiltfilt(sos, x); sosfilt(sos, x); sosfiltfilt(sos, x[:10], padlen=9)
//   sosfiltfilt(butter(2, 6, fs=30, output="sos"), x)
std::vector<double> ScipyInput(int n) {
  std::vector<double> x(n);
  for (int i = 0; i < n; ++i)
    x[i] = std::sin(0.3 * i) + 0.05 * std::pow(i, 1.5) + (i == 7 || i == 8 ? 3 : 0);
  return x;
}

TEST(Butterworth, MatchesScipy) {
  const std::vector<double> filtfilt = {
      -0.007409821082392326, 0.47586881691696564, 0.9572334350359702, 1.4283563638621215,
      1.869780784075003,     2.25145415989683,    2.538684232546082,  2.7018880165078327,
      2.72688286651158,      2.6220020268096578,  2.419360438065814,  2.1697629697818215,
      1.9330088594179469,    1.7666745011377523,  1.7164543587793117, 1.8101203629105824,
      2.0557607258078354,    2.443736729536556,   2.951055489944885,  3.546659250463969,
      4.19637126941856,      4.866726383741969,   5.5274530807588365, 6.152807310207874,
      6.722197821814248,     7.220570832700893,   7.638878260456912,  7.974714171010854,
      8.232955732372842,     8.426065843898785,   8.57365828693807,   8.701013122390366,
      8.836444892972962,     9.007721189846135,   9.238032350735828,  9.542241644926722,
      9.924223235643517,     10.375973439065817,  10.878856324322651, 11.406872782566586};
  const std::vector<double> once = {0.0,
                                    0.00020206331304836785,
                                    0.002092221764414716,
                                    0.010695792727064826,
                                    0.03646037020063608,
                                    0.09433194088205821,
                                    0.19942171473458759,
                                    0.36288087480462217,
                                    0.5947046697776219,
                                    0.9102313924262628,
                                    1.321543100505724,
                                    1.810083883368322,
                                    2.310131439281551,
                                    2.726579453586229,
                                    2.973807157292399,
                                    3.008737004318874,
                                    2.8439594010679516,
                                    2.5408473041963457,
                                    2.1896431263830913,
                                    1.8853860689722346,
                                    1.707134755376811,
                                    1.7049392342538576,
                                    1.895786914832597,
                                    2.267187111087718,
                                    2.785593807409648,
                                    3.4065195635059173,
                                    4.083713089494368,
                                    4.775775391890664,
                                    5.449688537875133,
                                    6.081630013792785,
                                    6.655980949365411,
                                    7.16357932092702,
                                    7.60009476178795,
                                    7.965042329647632,
                                    8.261551110953516,
                                    8.496675599956667,
                                    8.681851445114766,
                                    8.833068741110932,
                                    8.970439277869726,
                                    9.117016861058795};
  const std::vector<double> short_padlen9 = {
      0.10058165115706214, 0.6017492530079475, 1.0711946132976546, 1.4878539119685898,
      1.8271861723639056,  2.0655727058156166, 2.1873322068496113, 2.1916298728875483,
      2.095967222326049,   1.933858362040887};
  const std::vector<double> order2 = {
      -8.204127082828139e-07, 0.3728869248651912, 0.7105443921739023, 0.9582451479361801,
      1.1645531207414654,     1.664045004465641,  2.7536536152934508, 3.8561740754496516,
      3.8740592221671495,     2.8232505820020526, 1.8317252165623992, 1.5022736621573638,
      1.5545128462479898,     1.658919467695906,  1.7659751431680166, 1.9348714398672533,
      2.204566834463943,      2.578990354348175,  3.046695618162114,  3.5914674964717115,
      4.193373164921098,      4.828499347759397,  5.470393170876674,  6.092551788908266,
      6.670957593652624,      7.186246888217912,  7.625402101344903,  7.982882851897404,
      8.26110334021059,       8.47020808431044,   8.627168725228726,  8.754273079226184,
      8.877082965111693,      9.021979519306162,  9.213697789086208,  9.473742398294803,
      9.820160677109113,      10.265895242257468, 10.808872091447544, 11.415806857796088};
  const auto sos = DesignButterworthLowPass(5, 10, 120);
  const std::vector<double> x = ScipyInput(40);
  auto expect_all_near = [](const std::vector<double>& got, const std::vector<double>& want) {
    ASSERT_EQ(got.size(), want.size());
    for (size_t i = 0; i < got.size(); ++i) EXPECT_NEAR(got[i], want[i], 1e-11) << i;
  };
  expect_all_near(FilterForwardBackward(sos, x), filtfilt);
  expect_all_near(FilterOnce(sos, x), once);
  expect_all_near(FilterForwardBackward(sos, ScipyInput(10)), short_padlen9);
  expect_all_near(FilterForwardBackward(DesignButterworthLowPass(2, 6, 30), x), order2);
  // Same poles as SciPy's sections (its gain sits in the first section, ours
  // is spread as unit DC gain per section): a = [1, -0.57735, 0],
  // [1, -1.23321, 0.42399], [1, -1.50025, 0.73234], in some order.
  std::vector<std::pair<double, double>> a;
  for (const auto& s : sos) a.emplace_back(s.a[1], s.a[2]);
  std::sort(a.begin(), a.end());
  EXPECT_NEAR(a[0].first, -1.50024951, 1e-8);
  EXPECT_NEAR(a[0].second, 0.732338917, 1e-8);
  EXPECT_NEAR(a[1].first, -1.23320778, 1e-8);
  EXPECT_NEAR(a[1].second, 0.423985689, 1e-8);
  EXPECT_NEAR(a[2].first, -0.577350269, 1e-8);
  EXPECT_EQ(a[2].second, 0);
}

TEST(Butterworth, ConstantPassesUnchanged) {
  const auto sos = DesignButterworthLowPass(5, 10, 120);
  for (int n : {1, 2, 5, 18, 19, 200}) {
    SCOPED_TRACE(n);
    const std::vector<double> x(n, 731.25);
    const std::vector<double> y = FilterForwardBackward(sos, x);
    ASSERT_EQ(y.size(), x.size());
    for (double v : y) EXPECT_NEAR(v, 731.25, 1e-9);
  }
}

TEST(Butterworth, RampPassesUnchangedInTheInterior) {
  // Zero phase and unit DC gain: a straight line is a fixed point (the odd
  // extension continues it); only the start-up of each pass, which assumes a
  // constant input, disturbs the ends.
  for (int order : {2, 5}) {
    SCOPED_TRACE(order);
    const auto sos = DesignButterworthLowPass(order, 10, 120);
    std::vector<double> x(400);
    for (int i = 0; i < 400; ++i) x[i] = 300 - 2.5 * i;
    const std::vector<double> y = FilterForwardBackward(sos, x);
    // The start-up error decays to < 1e-6 px within ~80 samples (order 5 at
    // fc / fps = 1/12 rings longest).
    for (int i = 100; i < 300; ++i) EXPECT_NEAR(y[i], x[i], 1e-6) << i;
    for (int i = 0; i < 400; ++i) EXPECT_NEAR(y[i], x[i], 0.5) << i;  // ends stay close
  }
}

TEST(Butterworth, SymmetricPulseStaysSymmetricAroundItsPeak) {
  const auto sos = DesignButterworthLowPass(5, 8, 120);
  const int c = 300;  // far from both ends, so their start-up does not matter
  std::vector<double> x(2 * c + 1, 50.0);
  for (int i = 0; i <= 2 * c; ++i) {
    x[i] += 40 * std::exp(-0.5 * std::pow((i - c) / 3.0, 2));  // a fast joint excursion
  }
  const std::vector<double> y = FilterForwardBackward(sos, x);
  const int peak = static_cast<int>(std::max_element(y.begin(), y.end()) - y.begin());
  EXPECT_EQ(peak, c);
  for (int k = 1; k <= 200; ++k) EXPECT_NEAR(y[c + k], y[c - k], 1e-9) << k;
  EXPECT_LT(y[c], x[c]);  // it is smoothed, not passed through
  // One causal pass delays the peak: the test above would see it.
  const std::vector<double> once = FilterOnce(sos, x);
  EXPECT_GT(std::max_element(once.begin(), once.end()) - once.begin(), c + 1);
}

TEST(InterpolateGaps, HandWorkedGap) {
  std::vector<double> v = {0, 2, 0, 0, 8, 0, 10, 0};
  std::vector<bool> ok = {false, true, false, false, true, false, true, false};
  EXPECT_EQ(InterpolateGaps(v, ok), 3);
  EXPECT_EQ(ok, (std::vector<bool>{false, true, true, true, true, true, true, false}));
  EXPECT_EQ(v[2], 4);
  EXPECT_EQ(v[3], 6);
  EXPECT_EQ(v[5], 9);
  // No extrapolation: the ends stay as they were.
  EXPECT_EQ(v[0], 0);
  EXPECT_EQ(v[7], 0);

  std::vector<double> none(4, 1.0);
  std::vector<bool> none_ok(4, false);
  EXPECT_EQ(InterpolateGaps(none, none_ok), 0);
  EXPECT_EQ(none_ok, std::vector<bool>(4, false));
  std::vector<bool> one_ok = {false, false, true, false};
  EXPECT_EQ(InterpolateGaps(none, one_ok), 0);
}

constexpr int kRWrist = 2;  // index in kBodyJoints
constexpr int kLAnkle = 11;
constexpr int kRHip = 6;
constexpr int kLKnee = 10;

void SetJoint(LocalizedFrame& f, CocoJoint j, double x, double y) {
  f.pose.joints[static_cast<int>(j)].px = {x, y};
  f.pose.joints[static_cast<int>(j)].confidence = 0.7;
}

// Frames 0-9; the target found in 1-8 except 4. Right hip at (100 + 10 f,
// 300 - f); right wrist at (10 f, 5 f^2) but not found in frame 6; left ankle
// only in frame 3; left knee never.
LocalizedTrack HandTrack() {
  LocalizedTrack t;
  t.frames.resize(10);
  for (int f = 0; f < 10; ++f) {
    LocalizedFrame& lf = t.frames[f];
    lf.frame = f;
    if (f < 1 || f > 8 || f == 4) continue;
    lf.person_index = 0;
    lf.miss = LocalizationMiss::kNone;
    SetJoint(lf, CocoJoint::kRightHip, 100 + 10 * f, 300 - f);
    if (f != 6) SetJoint(lf, CocoJoint::kRightWrist, 10 * f, 5 * f * f);
    if (f == 3) SetJoint(lf, CocoJoint::kLeftAnkle, 77, 88);
    // Joints of a missing frame would not count; neither do these pixels of
    // a not-found joint.
    lf.pose.joints[CocoIndex(CocoJoint::kLeftKnee)].px = {1, 1};
  }
  // A frame the localization rejected keeps whatever pose it had: ignored.
  SetJoint(t.frames[4], CocoJoint::kRightHip, -999, -999);
  return t;
}

TEST(BuildJointTrajectory, InterpolatesHandWorkedGapsWithoutExtrapolating) {
  JointFilterOptions off;
  off.order = 0;
  const JointTrajectory t = BuildJointTrajectory(HandTrack(), 30, off);
  EXPECT_EQ(t.fps, 30);
  EXPECT_EQ(t.first_frame, 1);
  ASSERT_EQ(t.NumFrames(), 8);  // frames 1-8
  for (int i = 0; i < 8; ++i) {
    const int f = 1 + i;
    SCOPED_TRACE(f);
    // The hip is linear in f, so frame 4 interpolates exactly.
    ASSERT_TRUE(t.valid[i][kRHip]);
    EXPECT_NEAR(t.px[i][kRHip].x(), 100 + 10 * f, 1e-12);
    EXPECT_NEAR(t.px[i][kRHip].y(), 300 - f, 1e-12);
    EXPECT_FALSE(t.valid[i][kLKnee]);
    EXPECT_EQ(t.valid[i][kLAnkle], f == 3);
    ASSERT_TRUE(t.valid[i][kRWrist]);
  }
  EXPECT_EQ(t.px[2][kLAnkle], Eigen::Vector2d(77, 88));
  // Wrist: frame 4 between frames 3 (30, 45) and 5 (50, 125): (40, 85); frame
  // 6 between 5 and 7 (70, 245): (60, 185). Found frames unchanged.
  EXPECT_NEAR(t.px[3][kRWrist].x(), 40, 1e-12);
  EXPECT_NEAR(t.px[3][kRWrist].y(), 85, 1e-12);
  EXPECT_NEAR(t.px[5][kRWrist].x(), 60, 1e-12);
  EXPECT_NEAR(t.px[5][kRWrist].y(), 185, 1e-12);
  EXPECT_EQ(t.px[4][kRWrist], Eigen::Vector2d(50, 125));
  EXPECT_EQ(t.px[7][kRWrist], Eigen::Vector2d(80, 320));
}

TEST(BuildJointTrajectory, EmptyWhenNothingFound) {
  LocalizedTrack t;
  t.frames.resize(5);
  for (int f = 0; f < 5; ++f) t.frames[f].frame = f;
  const JointTrajectory j = BuildJointTrajectory(t, 60);
  EXPECT_EQ(j.NumFrames(), 0);
  EXPECT_EQ(j.fps, 60);
  EXPECT_EQ(BuildJointTrajectory(LocalizedTrack{}, 60).NumFrames(), 0);
}

TEST(BuildJointTrajectory, FilterRemovesJitterAndKeepsTheLine) {
  // A hip moving at constant velocity, with +-2 px uniform jitter and a
  // 10-frame gap; 120 fps, defaults (order 5, 10 Hz).
  const int n = 600;
  LocalizedTrack track;
  track.frames.resize(n);
  pcg32 rng(3, 1);
  auto line = [](int f) { return Eigen::Vector2d(200 + 0.8 * f, 400 - 0.3 * f); };
  for (int f = 0; f < n; ++f) {
    LocalizedFrame& lf = track.frames[f];
    lf.frame = f;
    if (f >= 300 && f < 310) continue;
    lf.person_index = 0;
    const double jx = UniformRange(rng, -2, 2);
    const double jy = UniformRange(rng, -2, 2);
    const Eigen::Vector2d p = line(f) + Eigen::Vector2d(jx, jy);
    SetJoint(lf, CocoJoint::kRightHip, p.x(), p.y());
  }
  const JointTrajectory t = BuildJointTrajectory(track, 120);
  ASSERT_EQ(t.NumFrames(), n);
  double raw = 0, filtered = 0;
  for (int f = 60; f < n - 60; ++f) {
    ASSERT_TRUE(t.valid[f][kRHip]);
    filtered += (t.px[f][kRHip] - line(f)).squaredNorm();
    if (!track.frames[f].Found()) continue;
    raw +=
        (track.frames[f].pose.joints[CocoIndex(CocoJoint::kRightHip)].px - line(f)).squaredNorm();
  }
  // White jitter keeps ~ 2 * cutoff / fps = 1/6 of its power below 10 Hz.
  EXPECT_LT(filtered, 0.35 * raw);
  // Without jitter the filtered line is the line.
  for (int f = 0; f < n; ++f) {
    if (!track.frames[f].Found()) continue;
    SetJoint(track.frames[f], CocoJoint::kRightHip, line(f).x(), line(f).y());
  }
  const JointTrajectory clean = BuildJointTrajectory(track, 120);
  for (int f = 100; f < n - 100; ++f) EXPECT_NEAR((clean.px[f][kRHip] - line(f)).norm(), 0, 1e-6);
}

TEST(BuildJointTrajectory, RejectsCutoffAtOrAboveNyquist) {
  EXPECT_THAT(InputErrorText([] { BuildJointTrajectory(HandTrack(), 20); }),
              HasSubstr("JointFilterOptions.cutoff_hz: must be below the Nyquist frequency"));
  EXPECT_THAT(InputErrorText([] { BuildJointTrajectory(HandTrack(), -1); }), HasSubstr("fps"));
}

std::string ReadAll(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

TEST(JointTrajectoryOutput, CsvAndJson) {
  JointFilterOptions off;
  off.order = 0;
  const JointTrajectory t = BuildJointTrajectory(HandTrack(), 30, off);
  TempDir dir;
  const std::string path = dir.File("batter.joints.csv");
  WriteJointTrajectoryCsv(path, t);
  std::istringstream lines(ReadAll(path));
  std::string header, row1, row3;
  std::getline(lines, header);
  EXPECT_EQ(
      header,
      "frame,right_shoulder_x,right_shoulder_y,right_elbow_x,right_elbow_y,right_wrist_x,"
      "right_wrist_y,left_shoulder_x,left_shoulder_y,left_elbow_x,left_elbow_y,left_wrist_x,"
      "left_wrist_y,right_hip_x,right_hip_y,right_knee_x,right_knee_y,right_ankle_x,"
      "right_ankle_y,left_hip_x,left_hip_y,left_knee_x,left_knee_y,left_ankle_x,left_ankle_y");
  std::getline(lines, row1);
  EXPECT_EQ(row1, "1,,,,,10.000,5.000,,,,,,,110.000,299.000,,,,,,,,,,");
  std::getline(lines, row3);  // frame 2
  std::getline(lines, row3);  // frame 3: the left ankle too
  EXPECT_EQ(row3, "3,,,,,30.000,45.000,,,,,,,130.000,297.000,,,,,,,,,77.000,88.000");
  int rows = 3;
  for (std::string l; std::getline(lines, l);) ++rows;
  EXPECT_EQ(rows, 8);

  const nlohmann::json j = JointTrajectoryToJson(t);
  EXPECT_EQ(j.at("format"), "legotracker.joint_trajectory/1");
  EXPECT_EQ(j.at("fps"), 30.0);
  EXPECT_EQ(j.at("first_frame"), 1);
  ASSERT_EQ(j.at("joints").size(), 12u);
  EXPECT_EQ(j.at("joints").at(0), "right_shoulder");
  EXPECT_EQ(j.at("joints").at(11), "left_ankle");
  ASSERT_EQ(j.at("frames").size(), 8u);
  const auto& f3 = j.at("frames").at(2);
  EXPECT_EQ(f3.at("frame"), 3);
  EXPECT_EQ(f3.at("joints_px").at("left_ankle"), nlohmann::json::array({77.0, 88.0}));
  EXPECT_TRUE(f3.at("joints_px").at("left_knee").is_null());
  EXPECT_EQ(f3.at("joints_px").size(), 12u);
}

}  // namespace
}  // namespace lego
