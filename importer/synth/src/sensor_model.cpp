#include "oris/synth/sensor_model.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>
#include <opencv2/imgproc.hpp>

namespace oris::synth {

namespace {

// The standard normal's quantile at p (Acklam's rational approximation, relative error below 1.2e-9).
double normal_quantile(double p) {
  static constexpr double a[] = {-3.969683028665376e+01, 2.209460984245205e+02, -2.759285104469687e+02,
                                 1.383577518672690e+02,  -3.066479806614716e+01, 2.506628277459239e+00};
  static constexpr double b[] = {-5.447609879822406e+01, 1.615858368580409e+02, -1.556989798598866e+02,
                                 6.680131188771972e+01,  -1.328068155288572e+01};
  static constexpr double c[] = {-7.784894002430293e-03, -3.223964580411365e-01, -2.400758277161838e+00,
                                 -2.549732539343734e+00, 4.374664141464968e+00,  2.938163982698783e+00};
  static constexpr double d[] = {7.784695709041462e-03, 3.224671290700398e-01, 2.445134137142996e+00, 3.754408661907416e+00};
  auto tail = [&](double q) {
    return (((((c[0] * q + c[1]) * q + c[2]) * q + c[3]) * q + c[4]) * q + c[5]) / ((((d[0] * q + d[1]) * q + d[2]) * q + d[3]) * q + 1);
  };
  if (p < 0.02425) return tail(std::sqrt(-2 * std::log(p)));
  if (p > 1 - 0.02425) return -tail(std::sqrt(-2 * std::log(1 - p)));
  const double q = p - 0.5, r = q * q;
  return (((((a[0] * r + a[1]) * r + a[2]) * r + a[3]) * r + a[4]) * r + a[5]) * q /
         (((((b[0] * r + b[1]) * r + b[2]) * r + b[3]) * r + b[4]) * r + 1);
}

// 65,536 equally likely standard normal values: the quantiles at (i + 0.5) / 65536.
const std::vector<float>& normal_quantiles() {
  static const std::vector<float> table = [] {
    std::vector<float> t(65536);
    for (size_t i = 0; i < t.size(); ++i) t[i] = float(normal_quantile((double(i) + 0.5) / 65536.0));
    return t;
  }();
  return table;
}

}  // namespace

cv::Mat expose(const cv::Mat& radiance, const SensorModel& sensor, SynthRandom& random) {
  CV_Assert(radiance.depth() == CV_32F && (radiance.channels() == 1 || radiance.channels() == 3));
  cv::Mat light = radiance;
  if (sensor.blur_sigma_px > 0.0) {
    cv::GaussianBlur(radiance, light, cv::Size(0, 0), sensor.blur_sigma_px, sensor.blur_sigma_px, cv::BORDER_REPLICATE);
  }
  const int channels = radiance.channels();
  cv::Mat out(radiance.rows, radiance.cols, CV_8UC(channels));
  const double cx = 0.5 * radiance.cols, cy = 0.5 * radiance.rows;
  const double corner2 = cx * cx + cy * cy;
  const double electrons_per_dn = sensor.full_well_e / 255.0;
  // Shot and read noise are independent Gaussians: one normal of their summed variance per value, looked
  // up in a table of 65,536 normal quantiles by 16 random bits (four values per SynthRandom draw), row-major.
  const std::vector<float>& normals = normal_quantiles();
  const double read_variance = sensor.read_noise_dn * sensor.read_noise_dn;
  std::uint64_t bits = 0;
  int left = 0;
  for (int y = 0; y < radiance.rows; ++y) {
    const float* in = light.ptr<float>(y);
    unsigned char* px = out.ptr<unsigned char>(y);
    const double dy = y + 0.5 - cy;
    for (int x = 0; x < radiance.cols; ++x) {
      const double dx = x + 0.5 - cx;
      const double falloff = 1.0 - sensor.vignetting * (dx * dx + dy * dy) / corner2;
      for (int c = 0; c < channels; ++c) {
        const double dn = std::max(0.0, 255.0 * falloff * in[x * channels + c]);
        const double sigma = std::sqrt(dn / electrons_per_dn + read_variance);  // DN: shot variance dn / (e-/DN)
        if (left == 0) {
          bits = random.next();
          left = 4;
        }
        const double z = normals[bits & 0xffff];
        bits >>= 16;
        --left;
        const double noisy = dn + sigma * z + 0.5;
        px[x * channels + c] = static_cast<unsigned char>(noisy <= 0.0 ? 0.0 : noisy >= 255.0 ? 255.0 : noisy);
      }
    }
  }
  return out;
}

}  // namespace oris::synth
