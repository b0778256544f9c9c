// Long shots: encode_correctives from frames spilled to a temporary file (CorrectiveSpillFile)
// writes the same bytes as from the frames in memory, its p99 is the exact order statistic of every
// per-vertex error, and the memory it takes does not grow with the shot once the shot is longer than
// the basis sample (1,024 frames): a child process's peak RSS for a 2x longer shot is measured.
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <cmath>
#include <filesystem>
#include <random>
#include <string>
#include <vector>

#include "oris/corrective_stream.h"
#include "oris/importer/codec/corrective_encoder.h"
#include "oris/importer/codec/corrective_frames.h"
#include "temp_dir.h"

using namespace oris::importer;

namespace {

// Frame f of a synthetic corrective on `vertices` vertices: a rank-4 moving field of a few mm, a slow
// drift and noise of 0.02 mm, metres (deterministic in f).
void synthetic_frame(int f, size_t vertices, std::vector<float>& out) {
  out.resize(vertices * 3);
  std::mt19937 rng(static_cast<unsigned>(f) * 7919u + 3u);
  std::uniform_real_distribution<double> noise(-2e-5, 2e-5);
  for (size_t i = 0; i < vertices; ++i)
    for (size_t c = 0; c < 3; ++c) {
      const double t = double(i) / double(vertices);
      double v = 0.4e-3 * std::cos(4 * t + double(c)) + 1e-7 * f * t;
      for (int k = 0; k < 4; ++k)
        v += 1e-3 * std::sin((k + 1) * 6.0 * t + double(c) + k) * std::sin(0.05 * (k + 1) * f + k);
      out[3 * i + c] = float(v + noise(rng));
    }
}

std::vector<uint32_t> vertex_list(size_t count) {
  std::vector<uint32_t> v(count);
  for (size_t i = 0; i < count; ++i) v[i] = uint32_t(2 * i + 5);
  return v;
}

TEST(CorrectiveLongShot, SpilledFramesEncodeToTheSameBytesAsFramesInMemory) {
  constexpr size_t kVertices = 300;
  const auto dir = oris::test::fresh_temp_dir("corrective_spill_same");
  for (const int frames : {1, 40, 1100}) {  // 1100: past the 1,024-frame basis sample
    std::vector<float> deltas, frame;
    oris::importer::CorrectiveSpillFile spill((dir / "out.glb").string(), kVertices * 3);
    for (int f = 0; f < frames; ++f) {
      synthetic_frame(f, kVertices, frame);
      deltas.insert(deltas.end(), frame.begin(), frame.end());
      spill.append(frame.data());
    }
    spill.flush();
    EXPECT_TRUE(std::filesystem::exists(spill.path()));
    oris::importer::CorrectiveEncodeOptions options;
    options.threads = 2;
    options.max_rank = 16;  // ranks 0, 8, 16 tried
    options.max_portable_rank = 16;
    const oris::importer::EncodedCorrectives in_memory = oris::importer::encode_correctives(vertex_list(kVertices), frames, deltas, options);
    const oris::importer::EncodedCorrectives spilled = oris::importer::encode_correctives(vertex_list(kVertices), spill, options);
    EXPECT_EQ(spilled.stream, in_memory.stream) << frames << " frames";
    EXPECT_EQ(spilled.max_error_mm, in_memory.max_error_mm);
    EXPECT_EQ(spilled.p99_error_mm, in_memory.p99_error_mm);
    EXPECT_EQ(spilled.portable.deltas, in_memory.portable.deltas);
    EXPECT_EQ(spilled.portable.weights, in_memory.portable.weights);
    EXPECT_EQ(spilled.portable.p99_error_mm, in_memory.portable.p99_error_mm);
  }
  // Each spill file is gone with its object.
  for (const auto& entry : std::filesystem::directory_iterator(dir)) ADD_FAILURE() << "left behind: " << entry.path();
}

TEST(CorrectiveLongShot, TheMeasuredP99IsTheExactOrderStatisticOfEveryError) {
  constexpr size_t kVertices = 250;
  constexpr int kFrames = 90;
  std::vector<float> deltas, frame;
  for (int f = 0; f < kFrames; ++f) {
    synthetic_frame(f, kVertices, frame);
    deltas.insert(deltas.end(), frame.begin(), frame.end());
  }
  oris::importer::CorrectiveEncodeOptions options;
  options.portable = false;
  const oris::importer::EncodedCorrectives e = oris::importer::encode_correctives(vertex_list(kVertices), kFrames, deltas, options);
  oris::CorrectiveStream stream;
  std::string parse_error;
  ASSERT_TRUE(stream.parse(reinterpret_cast<const uint8_t*>(e.stream.data()), e.stream.size(), &parse_error))
      << parse_error;
  std::vector<float> errors, decoded(kVertices * 3);
  for (int f = 0; f < kFrames; ++f) {
    ASSERT_TRUE(stream.decode_frame(f, decoded.data()));
    for (size_t i = 0; i < kVertices; ++i) {
      const float* x = deltas.data() + (size_t(f) * kVertices + i) * 3;
      const double dx = double(decoded[3 * i]) - x[0], dy = double(decoded[3 * i + 1]) - x[1],
                   dz = double(decoded[3 * i + 2]) - x[2];
      errors.push_back(float(std::sqrt(dx * dx + dy * dy + dz * dz) * 1e3));
    }
  }
  std::vector<float> sorted = errors;
  std::sort(sorted.begin(), sorted.end());
  EXPECT_EQ(e.p99_error_mm, double(sorted[size_t(double(sorted.size() - 1) * 0.99)]));
  EXPECT_EQ(e.max_error_mm, double(sorted.back()));
  EXPECT_GT(e.p99_error_mm, 0.0) << "the residual grid leaves some error";
}

constexpr const char* kMemoryTest = "CorrectiveLongShot.EncodeMemoryDoesNotGrowWithTheShot";
constexpr const char* kChildVariable = "ORIS_ENCODE_MEMORY_CHILD";  // "FRAMES VERTICES" in the child
constexpr const char* kChildDirVariable = "ORIS_ENCODE_MEMORY_DIR";  // where the child spills

// The child's work: spill `frames` synthetic frames and encode them; its exit status (0: done).
int spill_and_encode(const std::filesystem::path& dir, int frames, size_t vertices) {
  try {
    oris::importer::CorrectiveSpillFile spill((dir / ("shot" + std::to_string(frames))).string(), vertices * 3);
    std::vector<float> frame;
    for (int f = 0; f < frames; ++f) {
      synthetic_frame(f, vertices, frame);
      spill.append(frame.data());
    }
    spill.flush();
    oris::importer::CorrectiveEncodeOptions options;
    options.threads = 2;
    options.max_rank = 16;  // fewer per-frame coefficients, so what grows with the shot is small
    options.max_portable_rank = 16;
    const oris::importer::EncodedCorrectives e = oris::importer::encode_correctives(vertex_list(vertices), spill, options);
    return e.stream.empty() ? 2 : 0;
  } catch (...) {
    return 3;
  }
}

// Peak RSS (KiB) of a child process that spills `frames` synthetic frames and encodes them: this test
// binary run again on this test alone (kChildVariable set), so the child starts with a fresh heap. Under
// AddressSanitizer the child's quarantine is off (ASAN_OPTIONS quarantine_size_mb=0): the quarantine
// holds up to 256 MB of freed memory by default, which would measure the sanitizer, not the encoder.
long encode_peak_rss_kib(const std::filesystem::path& dir, int frames, size_t vertices) {
  const pid_t pid = ::fork();
  if (pid == 0) {
    const std::string work = std::to_string(frames) + " " + std::to_string(vertices);
    const char* asan = std::getenv("ASAN_OPTIONS");
    const std::string asan_options = std::string(asan ? asan : "") + (asan && *asan ? ":" : "") + "quarantine_size_mb=0";
    ::setenv(kChildVariable, work.c_str(), 1);
    ::setenv(kChildDirVariable, dir.c_str(), 1);
    ::setenv("ASAN_OPTIONS", asan_options.c_str(), 1);
    const std::string filter = std::string("--gtest_filter=") + kMemoryTest;
    char* args[] = {const_cast<char*>("oris_unit_tests"), const_cast<char*>(filter.c_str()), nullptr};
    ::execv("/proc/self/exe", args);
    ::_exit(4);
  }
  int status = 0;
  struct rusage usage {};
  if (pid < 0 || ::wait4(pid, &status, 0, &usage) != pid) return -1;
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) return -2 - (WIFEXITED(status) ? WEXITSTATUS(status) : 100);
  return usage.ru_maxrss;  // KiB on Linux
}

TEST(CorrectiveLongShot, EncodeMemoryDoesNotGrowWithTheShot) {
  if (const char* child = std::getenv(kChildVariable)) {  // the measured child (encode_peak_rss_kib)
    const char* dir = std::getenv(kChildDirVariable);
    int frames = 0;
    size_t vertices = 0;
    std::_Exit(dir && std::sscanf(child, "%d %zu", &frames, &vertices) == 2 ? spill_and_encode(dir, frames, vertices)
                                                                            : 5);
  }
  constexpr size_t kVertices = 1000;  // 12 KB of raw deltas a frame
  const auto dir = oris::test::fresh_temp_dir("corrective_spill_memory");
  const int short_frames = 1100, long_frames = 2200;
  const long short_kib = encode_peak_rss_kib(dir, short_frames, kVertices);
  const long long_kib = encode_peak_rss_kib(dir, long_frames, kVertices);
  ASSERT_GT(short_kib, 0) << "the child failed (" << short_kib << ")";
  ASSERT_GT(long_kib, 0) << "the child failed (" << long_kib << ")";
  // Holding the extra 1,100 frames would take 13 MB (raw float32), about 3x that as the encoder held
  // them before (the deltas, their centred copy and every per-vertex error), and a low rank's residual
  // as it was tried. What may grow: the per-frame coefficients, weights and the stream, about 1 KB a frame.
  const double extra_raw_kib = double(long_frames - short_frames) * kVertices * 12 / 1024.0;
  std::printf("encode peak RSS: %ld KiB for %d frames, %ld KiB for %d (raw frames: %.0f KiB more)\n", short_kib,
              short_frames, long_kib, long_frames, extra_raw_kib);
  EXPECT_LT(double(long_kib - short_kib), 0.3 * extra_raw_kib)
      << "peak RSS " << short_kib << " KiB for " << short_frames << " frames, " << long_kib << " KiB for "
      << long_frames;
}

}  // namespace
