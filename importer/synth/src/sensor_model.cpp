#include "oris/synth/sensor_model.h"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>

namespace oris::synth {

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
  for (int y = 0; y < radiance.rows; ++y) {
    const float* in = light.ptr<float>(y);
    unsigned char* px = out.ptr<unsigned char>(y);
    const double dy = y + 0.5 - cy;
    for (int x = 0; x < radiance.cols; ++x) {
      const double dx = x + 0.5 - cx;
      const double falloff = 1.0 - sensor.vignetting * (dx * dx + dy * dy) / corner2;
      for (int c = 0; c < channels; ++c) {
        const double dn = std::max(0.0, 255.0 * falloff * in[x * channels + c]);
        const double shot = std::sqrt(dn * electrons_per_dn) / electrons_per_dn;  // DN
        const double noisy = dn + shot * random.normal() + sensor.read_noise_dn * random.normal();
        px[x * channels + c] = static_cast<unsigned char>(std::clamp(std::lround(noisy), 0L, 255L));
      }
    }
  }
  return out;
}

}  // namespace oris::synth
