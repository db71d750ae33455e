#include "sim/render/sensor_model.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "tracker/core/input_error.h"

namespace lego {
namespace {

struct MeanVar {
  double mean = 0, var = 0;
  int n = 0;
};

// Oracle for a sample variance of n independent draws: (n-1)s²/σ² is χ²(n-1),
// i.e. for large n about Normal(n-1, 2(n-1)); accept within 5 standard deviations.
void ExpectVarianceMatches(const MeanVar& s, double expected_var, const std::string& what) {
  const double dof = s.n - 1;
  const double chi2 = dof * s.var / expected_var;
  EXPECT_NEAR(chi2, dof, 5 * std::sqrt(2 * dof))
      << what << ": variance " << s.var << " vs model " << expected_var;
  ::testing::Test::RecordProperty(what, "variance / model " + std::to_string(s.var / expected_var) +
                                            " (n " + std::to_string(s.n) + ")");
}

MeanVar RawChannelStats(const SensorOptions& o, float linear, int channel, int n, uint64_t key) {
  MeanVar s;
  std::vector<double> v(n);
  for (int i = 0; i < n; ++i) {
    v[i] = SensorRaw(o, Eigen::Vector3f::Constant(linear), key, static_cast<uint64_t>(i))[channel];
    s.mean += v[i];
  }
  s.n = n;
  s.mean /= n;
  for (double x : v) s.var += (x - s.mean) * (x - s.mean);
  s.var /= (n - 1);
  return s;
}

// Flat patch, bright: shot (Poisson ≈ Normal) + read noise, variance
// (λ + σ_r²) / FW² in raw units with λ = L · FW.
TEST(SensorModel, NoiseVarianceOnAFlatPatchMatchesShotPlusRead) {
  SensorOptions o;
  o.full_well_e = 10000;
  o.read_noise_e = 12;
  const float l = 0.2f;
  const double lambda = l * o.full_well_e;
  for (int c = 0; c < 3; ++c) {
    const MeanVar s = RawChannelStats(o, l, c, 100000, 77);
    const double var = (lambda + o.read_noise_e * o.read_noise_e) / (o.full_well_e * o.full_well_e);
    ExpectVarianceMatches(s, var, "bright channel " + std::to_string(c));
    EXPECT_NEAR(s.mean, l, 5 * std::sqrt(var / s.n));
  }
}

// Dark: the exact Poisson branch (λ = 6 electrons), no read noise: mean and
// variance both λ.
TEST(SensorModel, DarkPatchIsPoisson) {
  SensorOptions o;
  o.full_well_e = 10000;
  o.read_noise_e = 0;
  const float l = 6e-4f;
  const double lambda = static_cast<double>(l) * o.full_well_e;
  const MeanVar s = RawChannelStats(o, l, 1, 100000, 78);
  const double fw2 = o.full_well_e * o.full_well_e;
  ExpectVarianceMatches(s, lambda / fw2, "dark");
  EXPECT_NEAR(s.mean * o.full_well_e, lambda, 5 * std::sqrt(lambda / s.n));
  // Whole electrons only.
  for (int i = 0; i < 100; ++i) {
    const double e = SensorRaw(o, Eigen::Vector3f::Constant(l), 78, i).y() * o.full_well_e;
    EXPECT_NEAR(e, std::round(e), 1e-3);
  }
}

// Through the whole image path with a linear transfer (gamma 1): the 8-bit
// variance on a flat patch is (255 σ_raw)² plus the 1/12 of rounding.
TEST(SensorModel, EightBitVarianceOnAFlatImage) {
  SensorOptions o;
  o.full_well_e = 1000;
  o.read_noise_e = 8;
  o.gamma = 1;
  const float l = 0.5f;
  const cv::Mat linear(300, 300, CV_32FC3, cv::Scalar(l, l, l));
  const cv::Mat img = ApplySensor(o, linear, 1234, ParallelRunner(1));
  ASSERT_EQ(img.type(), CV_8UC3);
  const double raw_var =
      (l * o.full_well_e + o.read_noise_e * o.read_noise_e) / (o.full_well_e * o.full_well_e);
  const double expected = 255.0 * 255.0 * raw_var + 1.0 / 12.0;
  for (int c = 0; c < 3; ++c) {
    MeanVar s;
    s.n = img.rows * img.cols;
    for (int y = 0; y < img.rows; ++y)
      for (int x = 0; x < img.cols; ++x) s.mean += img.at<cv::Vec3b>(y, x)[c];
    s.mean /= s.n;
    for (int y = 0; y < img.rows; ++y)
      for (int x = 0; x < img.cols; ++x) {
        const double d = img.at<cv::Vec3b>(y, x)[c] - s.mean;
        s.var += d * d;
      }
    s.var /= (s.n - 1);
    ExpectVarianceMatches(s, expected, "8-bit channel " + std::to_string(c));
    EXPECT_NEAR(s.mean, 127.5, 0.2);
  }
  // Neighbouring pixels are independent (per-pixel streams): lag-1 correlation ~ 0.
  double c01 = 0, v = 0, m = 0;
  const int n = img.rows * (img.cols - 1);
  for (int y = 0; y < img.rows; ++y)
    for (int x = 0; x < img.cols; ++x) m += img.at<cv::Vec3b>(y, x)[1];
  m /= img.rows * img.cols;
  for (int y = 0; y < img.rows; ++y)
    for (int x = 0; x + 1 < img.cols; ++x) {
      const double a = img.at<cv::Vec3b>(y, x)[1] - m, b = img.at<cv::Vec3b>(y, x + 1)[1] - m;
      c01 += a * b;
      v += a * a;
    }
  EXPECT_NEAR(c01 / v, 0.0, 5 / std::sqrt(static_cast<double>(n)));
}

TEST(SensorModel, WhiteBalanceGammaAndIdentity) {
  SensorOptions o;
  o.noise = false;
  o.white_balance = Eigen::Vector3d(1.5, 1.0, 0.5);
  o.gamma = 2.2;
  const Eigen::Vector3f raw = SensorRaw(o, Eigen::Vector3f(0.2f, 0.3f, 0.8f), 1, 0);
  EXPECT_NEAR(raw.x(), 0.3, 1e-6);
  EXPECT_NEAR(raw.y(), 0.3, 1e-6);
  EXPECT_NEAR(raw.z(), 0.4, 1e-6);
  EXPECT_EQ(SensorEncode8(o, 0.3f), static_cast<int>(std::pow(0.3, 1 / 2.2) * 255 + 0.5));
  // Clipped at the well and after the gains.
  EXPECT_EQ(SensorRaw(o, Eigen::Vector3f(0.9f, 3.0f, -1.0f), 1, 0),
            Eigen::Vector3f(1.0f, 1.0f, 0.0f));
  SensorOptions id;
  id.noise = false;
  EXPECT_TRUE(id.IsIdentity());
  EXPECT_FALSE(o.IsIdentity());
  EXPECT_FALSE(SensorOptions().IsIdentity());  // noise on by default
  // sRGB: the renderer's encoder.
  EXPECT_EQ(SensorEncode8(id, 0.0031308f * 0.5f),
            static_cast<uint8_t>(12.92f * 0.0031308f * 0.5f * 255 + 0.5f));
  EXPECT_EQ(SensorEncode8(id, 1.0f), 255);
  EXPECT_EQ(SensorEncode8(id, 0.0f), 0);
}

TEST(SensorModel, SameBytesForAnyThreadCountAndKeyedByFrame) {
  SensorOptions o;
  cv::Mat linear(97, 131, CV_32FC3);
  cv::randu(linear, 0.0, 1.2);
  cv::Mat out[2];
  for (int k = 0; k < 2; ++k) {
    const ParallelRunner runner(k + 1);
    out[k] = ApplySensor(o, linear, SensorNoiseKey(5, "cam", 3), runner);
  }
  EXPECT_EQ(cv::norm(out[0], out[1], cv::NORM_INF), 0);
  const cv::Mat next = ApplySensor(o, linear, SensorNoiseKey(5, "cam", 4), ParallelRunner(2));
  EXPECT_GT(cv::norm(out[0], next, cv::NORM_L1), 0);
  EXPECT_NE(SensorNoiseKey(5, "cam", 3), SensorNoiseKey(5, "cam2", 3));
}

TEST(SensorModel, CheckNamesTheField) {
  SensorOptions o;
  o.full_well_e = 0;
  EXPECT_THROW(o.Check(), InputError);
  o = SensorOptions();
  o.gamma = 7;
  EXPECT_THROW(o.Check(), InputError);
  o = SensorOptions();
  o.white_balance = Eigen::Vector3d(1, 0, 1);
  EXPECT_THROW(o.Check(), InputError);
  EXPECT_NO_THROW(SensorOptions().Check());
}

}  // namespace
}  // namespace lego
