#include "oris/synth/synth_script.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>
#include <vector>

using namespace oris::importer;

namespace oris::synth {

namespace {

constexpr double kPi = std::numbers::pi;

double smoothstep(double e0, double e1, double x) {
  const double t = std::clamp((x - e0) / (e1 - e0), 0.0, 1.0);
  return t * t * (3.0 - 2.0 * t);
}
// 1 on [a, b], easing in over `ramp` frames before a and out after b.
double window(double f, double a, double b, double ramp) {
  return smoothstep(a - ramp, a, f) * (1.0 - smoothstep(b, b + ramp, f));
}
// A blink centred on frame c: closes in 3 frames, opens in 5.
double blink(double f, double c) { return f <= c ? smoothstep(c - 3, c, f) : 1.0 - smoothstep(c, c + 5, f); }

}  // namespace

WeightsTable scripted_performance(int frame_count, int first_frame) {
  const std::vector<std::string> names = {
      "eyeBlink_L", "eyeBlink_R", "eyeWide_L", "eyeWide_R", "browInnerUp", "mouthSmile_L", "mouthSmile_R",
      "jawOpen", "mouthClose", "mouthFunnel", "mouthPucker", "mouthLowerDown_L", "mouthLowerDown_R",
      "mouthUpperUp_L", "mouthUpperUp_R", "mouthPress_L", "mouthPress_R", "mouthRollUpper", "mouthRollLower"};
  WeightsTable t;
  t.names = names;
  t.values = Eigen::MatrixXd::Zero(frame_count, static_cast<Eigen::Index>(names.size()));
  for (int r = 0; r < frame_count; ++r) {
    t.frames.push_back(first_frame + r);
    const double f = r % kScriptFrames;
    const double blinks = std::max({blink(f, 40), blink(f, 100), blink(f, 200), blink(f, 228)});
    const double smile = 0.8 * window(f, 15, 55, 12);
    const double speech = window(f, 62, 125, 4);
    const double syllable = 0.5 + 0.5 * std::sin(2 * kPi * (f - 62) / 9.0);  // about 3.3 syllables a second
    const double shape = 0.5 + 0.5 * std::sin(2 * kPi * (f - 62) / 23.0);
    const double wide = window(f, kScriptWideOpenFrame - 3, kScriptWideOpenFrame + 3, 10);
    const double pressed = window(f, kScriptPressedFrame - 4, kScriptPressedFrame + 4, 6);
    const double roll_upper = window(f, 198, 208, 5), roll_lower = window(f, 218, 228, 5);
    const std::vector<double> row = {
        blinks,                                    // eyeBlink_L
        blinks,                                    // eyeBlink_R
        0.5 * wide,                                // eyeWide_L
        0.5 * wide,                                // eyeWide_R
        0.6 * wide + 0.3 * smile,                  // browInnerUp
        smile + 0.2 * speech * shape,              // mouthSmile_L
        smile + 0.15 * speech * shape,             // mouthSmile_R
        speech * (0.05 + 0.35 * syllable) + wide,  // jawOpen
        0.0,                                       // mouthClose (only with jawOpen: it closes an open jaw's lips)
        0.5 * speech * (1 - shape) * syllable,     // mouthFunnel
        0.4 * speech * (1 - shape) * (1 - syllable),  // mouthPucker
        0.3 * speech * syllable + 0.5 * wide,      // mouthLowerDown_L
        0.3 * speech * syllable + 0.5 * wide,      // mouthLowerDown_R
        0.2 * speech * shape + 0.4 * wide,         // mouthUpperUp_L
        0.2 * speech * shape + 0.4 * wide,         // mouthUpperUp_R
        pressed,                                   // mouthPress_L
        pressed,                                   // mouthPress_R
        roll_upper,                                // mouthRollUpper
        roll_lower,                                // mouthRollLower
    };
    for (size_t c = 0; c < row.size(); ++c)
      t.values(r, static_cast<Eigen::Index>(c)) = std::round(std::clamp(row[c], 0.0, 1.0) * 1e6) / 1e6;
  }
  return t;
}

}  // namespace oris::synth
