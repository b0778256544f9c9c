#include "footage_output.h"

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <future>
#include <memory>
#include <optional>

#include "oris/importer/core/atomic_file.h"
#include "oris/importer/core/parallel_for.h"
#include "oris/importer/core/progress.h"
#include "oris/importer/footage/footage_image.h"
#include "oris/importer/footage/footage_video_writer.h"

using namespace oris::importer;

namespace oris::cli {

namespace fs = std::filesystem;

FootageOutput write_footage(CommandFiles& files, const synth::FootageScene& shot, const Eigen::MatrixXd& weights,
                            const std::vector<int>& frame_numbers, double fps, const synth::FootageOptions& options,
                            std::uint64_t seed, const std::string& out, bool video, int threads, bool quiet) {
  const auto start = std::chrono::steady_clock::now();
  FootageOutput result;
  const fs::path folder = fs::path(out) / "footage";
  result.folder = folder.string();
  files.output_folder("--out", folder.string());
  const int ncam = int(shot.cameras.size()), n = int(frame_numbers.size());
  auto frame_path = [&](int camera, int frame) {
    char name[32];
    std::snprintf(name, sizeof name, "frame.%05d.png", frame);
    return (folder / shot.cameras[size_t(camera)].camera.name / name).string();
  };
  for (int c = 0; c < ncam; ++c) {
    const std::string name = shot.cameras[size_t(c)].camera.name;
    files.output_folder("--out", (folder / name).string());
    result.patterns.push_back((folder / name / "frame.%05d.png").string());
    for (int f : frame_numbers) files.output("--out", frame_path(c, f));
    if (video) {
      result.videos.push_back((folder / (name + ".mkv")).string());
      files.output("--out", result.videos.back());
    }
  }
  files.check();
  std::vector<std::unique_ptr<FootageVideoWriter>> writers;
  for (int c = 0; video && c < ncam; ++c) {
    const Camera& cam = shot.cameras[size_t(c)].camera;
    writers.push_back(std::make_unique<FootageVideoWriter>(result.videos[size_t(c)], fps, cam.width, cam.height, options.rgb));
  }

  const BlendshapeRig& rig = *shot.scene->rig;
  Progress progress("synth footage", n, quiet);
  // Each worker makes its renderer (an OSMesa context, the surface uploaded) on its own thread for each batch,
  // as synthesize_capture does: a context is never handed between threads.
  const int batch = std::max(8, 8 * threads);
  // A batch's frames are written (PNG files, video frames in order) on a thread of their own while the next
  // batch renders: the writing is serial, the rendering parallel.
  struct Batch {
    int first = 0, count = 0;
    std::vector<std::vector<cv::Mat>> images;
    std::vector<std::vector<std::string>> png;
  };
  std::future<void> writing;
  for (int first = 0; first < n; first += batch) {
    auto b = std::make_shared<Batch>();
    b->first = first;
    b->count = std::min(batch, n - first);
    b->images.resize(size_t(b->count));
    b->png.resize(size_t(b->count));
    parallel_for_with_state(
        b->count, threads, [] { return std::make_unique<synth::FootageThread>(); },
        [&](std::unique_ptr<synth::FootageThread>& renderer, int k) {
          const int i = first + k;
          const Vertices vertices = rig.evaluate(weights.row(i).transpose());
          std::optional<Vertices> previous;
          if (options.shutter_samples > 1 && i > 0) previous = rig.evaluate(weights.row(i - 1).transpose());
          b->images[size_t(k)] = synth::render_footage_frame(shot, vertices, previous ? &*previous : nullptr, i, options, seed,
                                                             *renderer);
          for (const cv::Mat& image : b->images[size_t(k)]) b->png[size_t(k)].push_back(encode_footage_png(image, PngPacking::noisy));
        });
    if (writing.valid()) writing.get();  // the batch before: done (or its error rethrown here)
    writing = std::async(std::launch::async, [&, b] {
      for (int k = 0; k < b->count; ++k)
        for (int c = 0; c < ncam; ++c) {
          write_file_atomically(frame_path(c, frame_numbers[size_t(b->first + k)]), b->png[size_t(k)][size_t(c)]);
          if (video) writers[size_t(c)]->write(b->images[size_t(k)][size_t(c)]);
        }
    });
    progress.advance(b->count);
  }
  if (writing.valid()) writing.get();
  for (auto& w : writers) w->commit();
  result.seconds_per_frame = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() / std::max(1, n);
  return result;
}

}  // namespace oris::cli
