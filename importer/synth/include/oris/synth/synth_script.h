// A scripted performance for the procedural rig (and any rig with ARKit shape names): blinks, smiles,
// speech-like jaw and lip motion, the mouth wide open, the lips pressed, lip rolls. Deterministic: a
// fixed function of the frame, for `scripts/make-bench-cases.sh` (`procedural-demo`) and the tests.
#pragma once

#include "oris/importer/formats/weights_table.h"

namespace oris::synth {

// The script's phases, as frame offsets from the first frame (at 30 fps, 8 s in all).
inline constexpr int kScriptFrames = 240;
inline constexpr int kScriptWideOpenFrame = 145;  // jawOpen 1, lips apart
inline constexpr int kScriptPressedFrame = 175;   // mouthPress_L/R 1: the lips pressed together

// `frame_count` rows from `first_frame` with ARKit columns (eyeBlink_L, ..., mouthRollLower); the script
// repeats after kScriptFrames frames.
importer::WeightsTable scripted_performance(int frame_count = kScriptFrames, int first_frame = 1);

}  // namespace oris::synth
