// Several threads playing one shared clip, each with its own players, give bit-identical results to
// one thread (built and run under ThreadSanitizer too: -fsanitize=thread).
#include <gtest/gtest.h>

#include <cstring>
#include <thread>
#include <vector>

#include "oris/runtime/player.h"
#include "runtime_test_clips.h"

namespace oris::runtime {
namespace {

// Every frame of both nodes at 2.5 evaluations per sample (whole and fractional times), concatenated.
std::vector<float> play_all(const std::shared_ptr<const Clip>& clip, const Overrides& overrides) {
  std::vector<float> all;
  for (size_t node = 0; node < clip->node_count(); ++node) {
    Player player(clip, node);
    std::string error;
    EXPECT_TRUE(player.set_overrides(overrides, &error)) << error;
    const size_t v = player.vertex_count();
    std::vector<float> positions(3 * v), normals(3 * v);
    for (int i = 0; i < int(2.5 * clip->frame_count()); ++i) {
      const double time = clip->start_time() + i / (2.5 * clip->fps());
      EXPECT_TRUE(player.evaluate(time, StridedSpan<float>::packed(Span<float>(positions)),
                                  StridedSpan<float>::packed(Span<float>(normals))));
      all.insert(all.end(), positions.begin(), positions.end());
      all.insert(all.end(), normals.begin(), normals.end());
    }
  }
  return all;
}

TEST(RuntimeConcurrency, ThreadsPlayingOneClipMatchOneThreadBitForBit) {
  std::string error;
  const std::shared_ptr<const Clip> clip = Clip::create(testing::two_node_clip_data(), &error);
  ASSERT_TRUE(clip) << error;
  Overrides overrides;
  overrides.corrective_amount = 0.8;
  WeightOverride jaw;
  jaw.target = "jawOpen";
  jaw.mode = OverrideMode::kAdd;
  jaw.value = 0.3;
  jaw.frames = std::array<int, 2>{108, 118};
  jaw.fade = {3, 1};
  overrides.layers.push_back({"jaw", "", {jaw}});

  const std::vector<float> reference = play_all(clip, overrides);
  constexpr int kThreads = 4;
  std::vector<std::vector<float>> results(kThreads);
  std::vector<std::thread> threads;
  for (int t = 0; t < kThreads; ++t)
    threads.emplace_back([&, t] {
      for (int repeat = 0; repeat < 3; ++repeat) results[size_t(t)] = play_all(clip, overrides);
    });
  for (std::thread& t : threads) t.join();
  for (int t = 0; t < kThreads; ++t) {
    ASSERT_EQ(results[size_t(t)].size(), reference.size());
    EXPECT_EQ(std::memcmp(results[size_t(t)].data(), reference.data(), reference.size() * sizeof(float)), 0) << t;
  }
}

}  // namespace
}  // namespace oris::runtime
