// `oris synth --footage`'s footage: every frame of the shot rendered by every helmet camera
// (synth/helmet_footage.h) into DIR/footage/<camera>/frame.%05d.png (the number is the capture frame),
// and with `video` into DIR/footage/<camera>.mkv as well (FFV1, lossless). Frames render in parallel in
// batches (one renderer per worker and batch) and are written in order on a thread of their own while the
// next batch renders; the files go through `files` (committed by the caller). Errors: InputError naming the file, RenderError.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "command_files.h"
#include "oris/synth/helmet_footage.h"

namespace oris::cli {

struct FootageOutput {
  std::string folder;  // DIR/footage
  std::vector<std::string> patterns;  // per camera: DIR/footage/<camera>/frame.%05d.png
  std::vector<std::string> videos;    // per camera, with video
  double seconds_per_frame = 0.0;     // rendering, encoding and writing, wall clock
};

// Registers every output with `files` (which must not have been committed) before rendering.
FootageOutput write_footage(CommandFiles& files, const synth::FootageScene& shot, const Eigen::MatrixXd& weights,
                            const std::vector<int>& frame_numbers, double fps, const synth::FootageOptions& options,
                            std::uint64_t seed, const std::string& out, bool video, int threads, bool quiet);

}  // namespace oris::cli
