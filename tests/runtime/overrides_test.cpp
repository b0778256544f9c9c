// Animator overrides in the runtime: compiling against a node, each mode with fades, frame ranges and
// layer order against hand-computed values, the node filter, errors naming what is unknown, mirroring.
#include <gtest/gtest.h>

#include <array>
#include <string>
#include <vector>

#include "oris/runtime/apply_overrides_job.h"
#include "oris/runtime/compiled_overrides.h"
#include "oris/runtime/mirror_overrides.h"

namespace oris::runtime {
namespace {

const std::vector<std::string> kTargets = {"jawOpen", "eyeBlink_L", "eyeBlink_R"};
const std::vector<std::string> kNodes = {"actor", "creature"};
constexpr int kFirst = 100, kLast = 120;  // the clip's frames

WeightOverride make(const std::string& target, OverrideMode mode, double value, double amount = 1.0,
                    std::optional<std::array<int, 2>> frames = std::nullopt, std::array<int, 2> fade = {0, 0}) {
  WeightOverride o;
  o.target = target;
  o.mode = mode;
  o.value = value;
  o.amount = amount;
  o.frames = frames;
  o.fade = fade;
  return o;
}

Overrides one_layer(std::vector<WeightOverride> overrides, const std::string& node = "") {
  Overrides o;
  o.layers.push_back({"layer", node, std::move(overrides)});
  return o;
}

CompiledOverrides compile(const Overrides& o, const std::string& node = "actor") {
  CompiledOverrides c;
  std::string error;
  EXPECT_TRUE(compile_overrides(o, node, kNodes, kTargets, kFirst, kLast, &c, &error)) << error;
  return c;
}

std::string compile_error(const Overrides& o) {
  CompiledOverrides c;
  std::string error;
  EXPECT_FALSE(compile_overrides(o, "actor", kNodes, kTargets, kFirst, kLast, &c, &error));
  return error;
}

// The weights {w0, w1, w2} after the overrides at `frame`.
std::vector<float> apply(const CompiledOverrides& c, double frame, std::vector<float> w) {
  const ApplyOverridesJob job{&c, frame, Span<float>(w)};
  EXPECT_TRUE(job.Run());
  return w;
}

TEST(RuntimeOverrides, ReplaceWithFadesRampsOverTheInclusiveFrameRange) {
  // replace jawOpen by 1 on frames 104 .. 110 with a 2-frame fade in and out; jawOpen is 0.2.
  const CompiledOverrides c = compile(one_layer({make("jawOpen", OverrideMode::kReplace, 1.0, 1.0, {{104, 110}}, {2, 2})}));
  const auto jaw = [&](double frame) { return apply(c, frame, {0.2f, 0.5f, 0.5f})[0]; };
  EXPECT_FLOAT_EQ(jaw(103), 0.2f);                   // before the range: untouched
  EXPECT_FLOAT_EQ(jaw(104), 0.2f + 0.8f / 3);        // a = 1/3
  EXPECT_FLOAT_EQ(jaw(105), 0.2f + 0.8f * 2 / 3);    // a = 2/3
  EXPECT_FLOAT_EQ(jaw(106), 1.0f);                   // a = 1
  EXPECT_FLOAT_EQ(jaw(108), 1.0f);
  EXPECT_FLOAT_EQ(jaw(109), 0.2f + 0.8f * 2 / 3);    // fading out
  EXPECT_FLOAT_EQ(jaw(110), 0.2f + 0.8f / 3);        // the last frame of the range
  EXPECT_FLOAT_EQ(jaw(111), 0.2f);
  EXPECT_FLOAT_EQ(jaw(104.5), 0.2f + 0.8f * 0.5f);   // between frames: linear, (104.5 - 103) / 3
  EXPECT_FLOAT_EQ(apply(c, 106, {0.2f, 0.5f, 0.5f})[1], 0.5f);  // other targets untouched
}

TEST(RuntimeOverrides, NoFadeCoversExactlyTheRange) {
  const CompiledOverrides c = compile(one_layer({make("eyeBlink_L", OverrideMode::kReplace, 1.0, 1.0, {{105, 105}})}));
  EXPECT_FLOAT_EQ(apply(c, 104, {0, 0, 0})[1], 0.0f);
  EXPECT_FLOAT_EQ(apply(c, 105, {0, 0, 0})[1], 1.0f);
  EXPECT_FLOAT_EQ(apply(c, 106, {0, 0, 0})[1], 0.0f);
  EXPECT_FLOAT_EQ(apply(c, 105.25, {0, 0, 0})[1], 0.75f);  // eases out over the next interval
}

TEST(RuntimeOverrides, AddMultiplyMuteWithAmounts) {
  EXPECT_FLOAT_EQ(apply(compile(one_layer({make("jawOpen", OverrideMode::kAdd, -0.1, 0.5)})), 107, {0.2f, 0, 0})[0], 0.15f);
  // multiply: lerp(0.5, 0.5 x 0.8, 0.5) = 0.45
  EXPECT_FLOAT_EQ(apply(compile(one_layer({make("jawOpen", OverrideMode::kMultiply, 0.8, 0.5)})), 107, {0.5f, 0, 0})[0],
                  0.45f);
  // mute: lerp(0.6, 0, 0.25) = 0.45, whatever the value
  EXPECT_FLOAT_EQ(apply(compile(one_layer({make("jawOpen", OverrideMode::kMute, 123.0, 0.25)})), 107, {0.6f, 0, 0})[0],
                  0.45f);
  // add beyond 1 is not clamped
  EXPECT_FLOAT_EQ(apply(compile(one_layer({make("jawOpen", OverrideMode::kAdd, 0.5)})), 107, {0.9f, 0, 0})[0], 1.4f);
}

TEST(RuntimeOverrides, WholeClipFadeRampsFromTheClipsEnds) {
  // No frames, fade [0, 5]: the range is the clip's 100 .. 120.
  const CompiledOverrides c = compile(one_layer({make("jawOpen", OverrideMode::kReplace, 1.0, 1.0, std::nullopt, {0, 5})}));
  EXPECT_FLOAT_EQ(apply(c, 100, {0, 0, 0})[0], 1.0f);
  EXPECT_FLOAT_EQ(apply(c, 115, {0, 0, 0})[0], 1.0f);
  EXPECT_FLOAT_EQ(apply(c, 116, {0, 0, 0})[0], 5.0f / 6);
  EXPECT_FLOAT_EQ(apply(c, 120, {0, 0, 0})[0], 1.0f / 6);
}

TEST(RuntimeOverrides, LayersApplyInOrderEachToTheWeightLeftBefore) {
  Overrides replace_then_multiply;
  replace_then_multiply.layers.push_back({"set", "", {make("jawOpen", OverrideMode::kReplace, 1.0)}});
  replace_then_multiply.layers.push_back({"scale", "", {make("jawOpen", OverrideMode::kMultiply, 0.5)}});
  EXPECT_FLOAT_EQ(apply(compile(replace_then_multiply), 110, {0.2f, 0, 0})[0], 0.5f);  // (1) x 0.5
  Overrides multiply_then_replace;
  multiply_then_replace.layers = {replace_then_multiply.layers[1], replace_then_multiply.layers[0]};
  EXPECT_FLOAT_EQ(apply(compile(multiply_then_replace), 110, {0.2f, 0, 0})[0], 1.0f);
  // Within a layer too: add 0.1 then replace halfway to 0: lerp(0.3, 0, 0.5) = 0.15
  const CompiledOverrides within = compile(
      one_layer({make("jawOpen", OverrideMode::kAdd, 0.1), make("jawOpen", OverrideMode::kReplace, 0.0, 0.5)}));
  EXPECT_FLOAT_EQ(apply(within, 110, {0.2f, 0, 0})[0], 0.15f);
}

TEST(RuntimeOverrides, NodeFilterPicksTheLayersOfTheNode) {
  Overrides o;
  o.layers.push_back({"actor only", "actor", {make("jawOpen", OverrideMode::kReplace, 1.0)}});
  o.layers.push_back({"creature only", "creature", {make("eyeBlink_L", OverrideMode::kReplace, 1.0)}});
  o.layers.push_back({"everyone", "", {make("eyeBlink_R", OverrideMode::kReplace, 1.0)}});
  EXPECT_EQ(apply(compile(o, "actor"), 110, {0, 0, 0}), (std::vector<float>{1, 0, 1}));
  EXPECT_EQ(apply(compile(o, "creature"), 110, {0, 0, 0}), (std::vector<float>{0, 1, 1}));
}

TEST(RuntimeOverrides, CorrectiveAmountIsCarriedAndChecked) {
  Overrides o;
  o.corrective_amount = 0.25;
  EXPECT_DOUBLE_EQ(compile(o).corrective_amount, 0.25);
  o.corrective_amount = 1.5;
  EXPECT_NE(compile_error(o).find("corrective_amount"), std::string::npos);
}

TEST(RuntimeOverrides, ErrorsNameTheUnknownTargetOrNode) {
  const std::string target = compile_error(one_layer({make("jawOpen", OverrideMode::kAdd, 0.1), make("jawOpenn", OverrideMode::kAdd, 0.1)}));
  EXPECT_NE(target.find("\"jawOpenn\""), std::string::npos) << target;
  EXPECT_NE(target.find("layers[0] (layer).overrides[1]"), std::string::npos) << target;
  const std::string node = compile_error(one_layer({make("jawOpen", OverrideMode::kAdd, 0.1)}, "creatur"));
  EXPECT_NE(node.find("\"creatur\""), std::string::npos) << node;
  EXPECT_NE(node.find("actor, creature"), std::string::npos) << node;
  EXPECT_NE(compile_error(one_layer({make("jawOpen", OverrideMode::kAdd, 0.1, 1.0, {{110, 104}})})).find("frames"),
            std::string::npos);
  EXPECT_NE(compile_error(one_layer({make("jawOpen", OverrideMode::kAdd, 0.1, 1.0, std::nullopt, {-1, 0})})).find("fade"),
            std::string::npos);
  // A layer for another node is not checked against this node's targets.
  CompiledOverrides c;
  EXPECT_TRUE(compile_overrides(one_layer({make("snarl", OverrideMode::kAdd, 0.1)}, "creature"), "actor", kNodes,
                                kTargets, kFirst, kLast, &c, nullptr));
  EXPECT_TRUE(c.overrides.empty());
}

TEST(RuntimeOverrides, JobValidatesItsSizes) {
  const CompiledOverrides c = compile(one_layer({make("jawOpen", OverrideMode::kAdd, 0.1)}));
  std::vector<float> two(2, 0.0f);
  EXPECT_FALSE((ApplyOverridesJob{&c, 110, Span<float>(two)}.Run()));
  EXPECT_EQ(two, (std::vector<float>{0, 0}));
  EXPECT_FALSE((ApplyOverridesJob{nullptr, 110, Span<float>(two)}.Validate()));
}

TEST(RuntimeMirror, SwapsSidesAndKeepsUnsidedNames) {
  EXPECT_EQ(mirrored_target_name("eyeBlink_L"), "eyeBlink_R");
  EXPECT_EQ(mirrored_target_name("eyeBlink_R"), "eyeBlink_L");
  EXPECT_EQ(mirrored_target_name("jawOpen"), "jawOpen");
  EXPECT_EQ(mirrored_target_name("mouth_Left"), "mouth_Left");
  EXPECT_EQ(mirrored_target_name("L"), "L");
  const WeightOverride blink = make("eyeBlink_L", OverrideMode::kReplace, 1.0, 0.5, {{104, 110}}, {2, 3});
  const WeightOverride m = mirrored(blink);
  EXPECT_EQ(m.target, "eyeBlink_R");
  EXPECT_EQ(m.mode, blink.mode);
  EXPECT_EQ(m.value, blink.value);
  EXPECT_EQ(m.amount, blink.amount);
  EXPECT_EQ(m.frames, blink.frames);
  EXPECT_EQ(m.fade, blink.fade);
}

TEST(RuntimeMirror, MirroredLayerAppliesOnTheOtherSide) {
  const OverrideLayer layer{"blink", "actor", {make("eyeBlink_L", OverrideMode::kReplace, 1.0), make("jawOpen", OverrideMode::kAdd, 0.25)}};
  Overrides mirrored_overrides;
  mirrored_overrides.layers.push_back(mirror_layer(layer));
  EXPECT_EQ(apply(compile(mirrored_overrides), 110, {0, 0, 0}), (std::vector<float>{0.25f, 0, 1}));
  Overrides both;
  both.layers.push_back(symmetrize_layer(layer));
  EXPECT_EQ(both.layers[0].overrides.size(), 3u);  // blink L, blink R, jaw once
  EXPECT_EQ(apply(compile(both), 110, {0, 0, 0}), (std::vector<float>{0.25f, 1, 1}));
  // A side already overridden is not overridden twice.
  const OverrideLayer sided{"x", "", {make("eyeBlink_L", OverrideMode::kAdd, 0.5), make("eyeBlink_R", OverrideMode::kAdd, 0.1)}};
  EXPECT_EQ(symmetrize_layer(sided).overrides.size(), 2u);
}

}  // namespace
}  // namespace oris::runtime
