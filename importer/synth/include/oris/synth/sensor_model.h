// SensorModel: what a helmet camera's optics and sensor do to the light that reaches them, for the
// synthetic footage and calibration sequence: a Gaussian blur (the lens's point spread), radial
// vignetting, photon shot noise and read noise, then 8-bit quantization. Radiance 1.0 is 255 DN at the
// image centre before noise. Deterministic for a SynthRandom (noise drawn in row-major order, four values per draw); safe from
// any thread with its own generator.
#pragma once

#include <opencv2/core.hpp>

#include "oris/synth/synth_random.h"

namespace oris::synth {

struct SensorModel {
  double blur_sigma_px = 0.7;   // the lens's point spread, pixels (0: none)
  double vignetting = 0.4;      // fraction of light lost at the sensor's corners (quadratic in the radius)
  double full_well_e = 8000.0;  // electrons at 255 DN: shot noise sqrt(e) electrons
  double read_noise_dn = 1.5;   // std. dev., DN
};

// An 8-bit image (CV_8UC1 from CV_32FC1, CV_8UC3 from CV_32FC3) of `radiance` through `sensor`.
cv::Mat expose(const cv::Mat& radiance, const SensorModel& sensor, SynthRandom& random);

}  // namespace oris::synth
