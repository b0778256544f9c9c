// A roto artist's error on a traced curve: a smooth low-frequency wobble across the curve (three
// random sine modes along its arc length) plus independent per-point jitter, both scaled by
// `noise_px` (`oris synth --noise-px`). noise_px = 0 leaves the curve unchanged.
#pragma once

#include <vector>

#include <Eigen/Core>

#include "oris/synth/synth_random.h"

namespace oris::synth {

// Mode k (1..3) moves the curve along its normal by noise_px * a_k / k * sin(pi k t + phi_k), t in
// [0, 1] the arc-length fraction, a_k standard normal, phi_k uniform; the jitter is 0.5 * noise_px
// per axis. Draws the same count of numbers whatever the curve, so later curves' noise does not depend
// on this one's length.
void add_curve_noise(std::vector<Eigen::Vector2d>& points, double noise_px, SynthRandom& rng);

}  // namespace oris::synth
