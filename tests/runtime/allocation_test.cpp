// Nothing allocates per frame: global operator new / delete are replaced in this executable and count
// the calls made on the current thread; every job's Run() and Player::evaluate must make none.
#include <gtest/gtest.h>

#include <cstdlib>
#include <new>
#include <vector>

#include "oris/runtime/apply_overrides_job.h"
#include "oris/runtime/decode_correctives_job.h"
#include "oris/runtime/evaluate_normals_job.h"
#include "oris/runtime/evaluate_positions_job.h"
#include "oris/runtime/player.h"
#include "oris/runtime/sample_weights_job.h"
#include "runtime_test_clips.h"

namespace {
thread_local size_t g_allocations = 0;
thread_local size_t g_deallocations = 0;

void* counted_allocation(size_t size) {
  ++g_allocations;
  if (void* p = std::malloc(size == 0 ? 1 : size)) return p;
  throw std::bad_alloc();
}
}  // namespace

void* operator new(size_t size) { return counted_allocation(size); }
void* operator new[](size_t size) { return counted_allocation(size); }
void* operator new(size_t size, const std::nothrow_t&) noexcept {
  ++g_allocations;
  return std::malloc(size == 0 ? 1 : size);
}
void* operator new[](size_t size, const std::nothrow_t&) noexcept {
  ++g_allocations;
  return std::malloc(size == 0 ? 1 : size);
}
void operator delete(void* p) noexcept {
  if (p) ++g_deallocations;
  std::free(p);
}
void operator delete[](void* p) noexcept {
  if (p) ++g_deallocations;
  std::free(p);
}
void operator delete(void* p, size_t) noexcept {
  if (p) ++g_deallocations;
  std::free(p);
}
void operator delete[](void* p, size_t) noexcept {
  if (p) ++g_deallocations;
  std::free(p);
}

namespace oris::runtime {
namespace {

// Counts the allocations and deallocations `f` makes on this thread.
template <class F>
size_t heap_calls(F&& f) {
  const size_t a = g_allocations, d = g_deallocations;
  f();
  return (g_allocations - a) + (g_deallocations - d);
}

TEST(RuntimeAllocation, TheCounterSeesAllocations) {
  EXPECT_GE(heap_calls([] { std::vector<int> v(100); }), 2u);
}

TEST(RuntimeAllocation, PlayerEvaluateAllocatesNothing) {
  std::string error;
  const auto clip = Clip::create(testing::two_node_clip_data(), &error);
  ASSERT_TRUE(clip) << error;
  Overrides overrides;
  overrides.corrective_amount = 0.75;
  WeightOverride blink;
  blink.target = "eyeBlink_L";
  blink.value = 1;
  blink.frames = std::array<int, 2>{104, 110};
  blink.fade = {2, 2};
  overrides.layers.push_back({"blink", "", {blink}});
  for (size_t node : {size_t(0), size_t(1)}) {
    Player player(clip, node);
    ASSERT_TRUE(player.set_overrides(overrides, &error)) << error;
    const size_t v = player.vertex_count();
    std::vector<float> positions(3 * v), normals(3 * v), interleaved(8 * v);
    const size_t calls = heap_calls([&] {
      for (int i = 0; i < 120; ++i) {
        const double time = (clip->start_time() - 0.1) + i * (0.37 / clip->fps());  // fractional, cache misses
        EXPECT_TRUE(player.evaluate(time, StridedSpan<float>::packed(Span<float>(positions)),
                                    StridedSpan<float>::packed(Span<float>(normals))));
        EXPECT_TRUE(player.evaluate(time, StridedSpan<float>(interleaved.data(), v, 32),
                                    StridedSpan<float>(interleaved.data() + 3, v, 32)));
      }
    });
    EXPECT_EQ(calls, 0u) << clip->node(node).name();
    if (node == 0) {
      EXPECT_GT(player.corrective_decodes(), 0u);  // the actor decodes its stream
    }
  }
}

TEST(RuntimeAllocation, JobsRunAllocatesNothing) {
  std::string error;
  const auto clip = Clip::create(testing::two_node_clip_data(), &error);
  ASSERT_TRUE(clip) << error;
  const ClipNode& node = clip->node(0);
  CompiledOverrides compiled;
  Overrides overrides;
  overrides.layers.push_back({"x", "actor", {WeightOverride{"jawOpen", OverrideMode::kMultiply, 0.5, 1.0, std::nullopt, {3, 3}}}});
  ASSERT_TRUE(compile_overrides(overrides, *clip, 0, &compiled, &error)) << error;
  const size_t v = node.vertex_count(), c = node.corrective_vertex_count();
  std::vector<float> w(node.target_count()), corrective(3 * c), scratch(3 * c), positions(3 * v), normals(3 * v);
  const size_t calls = heap_calls([&] {
    for (double time : {0.2, 0.41, 0.55, 1.3}) {
      EXPECT_TRUE((SampleWeightsJob{&node.weights(), time, node.target_count(), Span<float>(w)}.Run()));
      EXPECT_TRUE((ApplyOverridesJob{&compiled, clip->frame_at(time), Span<float>(w)}.Run()));
      EXPECT_TRUE((DecodeCorrectivesJob{&node, clip->frame_count(), clip->sample_at(time), Span<float>(corrective),
                                        Span<float>(scratch)}.Run()));
      EvaluatePositionsJob evaluate;
      evaluate.node = &node;
      evaluate.weights = Span<const float>(w);
      evaluate.corrective0 = Span<const float>(corrective);
      evaluate.positions = StridedSpan<float>::packed(Span<float>(positions));
      EXPECT_TRUE(evaluate.Run());
      EXPECT_TRUE((EvaluateNormalsJob{&node, StridedSpan<const float>::packed(Span<const float>(positions)),
                                      StridedSpan<float>::packed(Span<float>(normals)), Span<float>()}.Run()));
    }
  });
  EXPECT_EQ(calls, 0u);
}

}  // namespace
}  // namespace oris::runtime
