// The clip loader fuzz body, shared by the libFuzzer target (load_clip_fuzz.cpp) and the unit test that
// replays the seed corpus and deterministic mutations (tests/unit/load_clip_fuzz_test.cpp).
#pragma once

#include <cstdint>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "corrective_stream_writer.h"  // runtime/src (oris_runtime_internal)
#include "oris/corrective_stream.h"
#include "oris/gltf/clip.h"
#include "oris/loader/load_clip.h"
#include "oris/runtime/player.h"

namespace oris::fuzz {

// Evaluation work (floats touched, summed over evaluated frames) allowed for one loaded input, so a small
// input with many frames x vertices cannot stall the fuzzer.
constexpr uint64_t kMaxEvaluateWork = uint64_t(1) << 22;

// Loads `size` bytes as a clip .glb. Returns "" when every property holds, else what broke: a rejected
// input throws std::runtime_error with a message that names the file (anything else escaping is a bug:
// libFuzzer reports it as a crash); a loaded clip has at least one node, and a Player on each node
// evaluates positions and normals at every sample's time (within kMaxEvaluateWork), between samples and
// out of range, with and without correctives, never writing past the caller's buffer.
inline std::string check_load_clip(const uint8_t* data, size_t size) {
  const std::string bytes(reinterpret_cast<const char*>(data), size);
  std::shared_ptr<const runtime::Clip> clip;
  try {
    clip = loader::load_clip_from_memory(bytes, "fuzz.glb");
  } catch (const std::runtime_error& e) {
    const std::string message = e.what();
    if (message.find("fuzz.glb") == std::string::npos) return "an error that does not name the file: " + message;
    return "";
  }
  if (!clip || clip->node_count() < 1) return "a loaded clip without nodes";
  uint64_t work = 0;
  for (size_t n = 0; n < clip->node_count(); ++n) {
    runtime::Player player(clip, n);
    const size_t floats = 3 * player.vertex_count();
    std::vector<float> positions(floats + 1), normals(floats + 1);
    const float sentinel = 12345.0f;
    positions[floats] = normals[floats] = sentinel;
    const auto packed = [floats](std::vector<float>& v) {
      return runtime::StridedSpan<float>::packed(runtime::Span<float>(v.data(), floats));
    };
    const uint64_t frame_work = floats + 3 * clip->node(n).targets().vertices.size() +
                                3 * uint64_t(clip->node(n).corrective_vertex_count()) *
                                    (uint64_t(clip->node(n).correctives().stream.rank()) + 2);
    for (int corrected = 1; corrected >= 0; --corrected) {
      player.set_correctives_enabled(corrected == 1);
      for (int i = -1; i <= clip->frame_count() && work + frame_work <= kMaxEvaluateWork; ++i, work += frame_work) {
        // i = -1 and frame_count: out of range (clamped); odd i also between samples.
        const double sample = i + (i % 2 ? 0.5 : 0.0);
        const double time_s = (clip->start_frame() - clip->time_origin_frame() + sample) / clip->fps();
        if (!player.evaluate(time_s, packed(positions), packed(normals)))
          return "evaluate failed at sample " + std::to_string(sample) + " of node " + std::to_string(n);
        if (positions[floats] != sentinel || normals[floats] != sentinel) return "evaluate wrote past #V x 3";
      }
    }
  }
  return "";
}

// A tiny seed clip: a `columns` x 3 grid, 2 shapes, `frames` samples, correctives on every other vertex
// with `codec` ("raw", "pca_residual" or "" for none) and, when `portable`, 1 + 1 portable targets.
inline gltf::Clip seed_clip(int columns, int frames, const std::string& codec, bool portable) {
  gltf::Clip c;
  const uint32_t w = uint32_t(columns), v = 3 * w;
  for (uint32_t y = 0; y < 3; ++y)
    for (uint32_t x = 0; x < w; ++x) c.mesh.positions.insert(c.mesh.positions.end(), {0.01f * x, 0.01f * y, 0.001f * x * y});
  for (uint32_t y = 0; y < 2; ++y)
    for (uint32_t x = 0; x + 1 < w; ++x) {
      const uint32_t a = y * w + x;
      c.mesh.indices.insert(c.mesh.indices.end(), {a, a + 1, a + w + 1, a, a + w + 1, a + w});
    }
  c.mesh.target_names = {"jawOpen", "eyeBlink_L"};
  c.mesh.target_deltas.assign(2, std::vector<float>(3 * v, 0.0f));
  for (uint32_t i = 0; i < v; ++i) {
    if (i % 3 == 0) c.mesh.target_deltas[0][3 * i + 1] = -0.002f * float(i % 5 + 1);
    c.mesh.target_deltas[1][3 * i + 2] = 0.0005f * float(i % 4);
  }
  c.fps = 30.0;
  c.time_origin_frame = 10;
  c.start_frame = 12;
  c.frame_count = frames;
  for (int f = 0; f < frames; ++f) c.weights.insert(c.weights.end(), {0.1f * float(f % 10), 1.0f - 0.05f * float(f % 20)});
  std::vector<uint32_t> vertices;
  for (uint32_t i = 0; i < v; i += 2) vertices.push_back(i);
  const size_t cf = 3 * vertices.size();
  if (codec == "raw" || codec == "pca_residual") {
    gltf::ClipCorrectives k;
    k.vertices = vertices;
    k.codec = *gltf::parse_corrective_codec(codec);
    if (codec == "raw") {
      for (int f = 0; f < frames; ++f)
        for (size_t j = 0; j < cf; ++j) k.deltas.push_back(1e-4f * float((f + int(j)) % 7) - 3e-4f);
    } else {
      std::vector<float> mean(cf), coefficients;
      std::vector<int16_t> basis16(cf);
      std::vector<int8_t> basis8(cf);
      for (size_t j = 0; j < cf; ++j) {
        mean[j] = 1e-4f * float(j % 3);
        basis16[j] = int16_t(300 * int(j % 5) - 600);
        basis8[j] = int8_t(int(j % 9) - 4);
      }
      std::vector<uint8_t> residual;
      std::vector<uint32_t> offsets = {0};
      for (int f = 0; f < frames; ++f) {
        coefficients.insert(coefficients.end(), {float(f) - 1.5f, 0.5f * float(f)});
        std::vector<int32_t> q(cf, 0);
        q[size_t(f) % cf] = (f % 2 ? 1 : -3);  // one entry, an escape on even frames
        oris::append_frame_residual(q, residual);
        offsets.push_back(uint32_t(residual.size()));
      }
      k.stream = oris::build_corrective_stream(uint32_t(frames), uint32_t(vertices.size()), 1, 1e-4f, mean,
                                               {2e-5f, 1e-4f}, basis16, basis8, coefficients, offsets, residual);
      k.tolerance_mm = 0.1;
      k.max_error_mm = 0.05;
    }
    c.correctives = k;
  }
  if (portable) {
    gltf::ClipPortableCorrectives p;
    p.target_deltas.assign(2, std::vector<float>(3 * v, 0.0f));
    for (uint32_t i : vertices) {
      p.target_deltas[0][3 * i] = 2e-4f;
      p.target_deltas[1][3 * i + 1] = -1e-4f * float(i % 3);
    }
    for (int f = 0; f < frames; ++f) p.weights.insert(p.weights.end(), {1.0f, float(f) / float(frames)});
    p.max_error_mm = 0.2;
    c.portable = p;
  }
  c.provenance_json = R"({"rig":"seed","capture":"seed"})";
  return c;
}

// Two nodes (`oris retarget`'s layout): seed_clip(4, 5, "pca_residual", true) as the actor and a
// creature (the same grid, wider) with raw correctives and portable targets of its own.
inline gltf::Clip seed_two_node_clip() {
  gltf::Clip c = seed_clip(4, 5, "pca_residual", true);
  gltf::ClipNode creature = seed_clip(4, 5, "raw", true);
  creature.node_name = "creature";
  for (size_t i = 0; i < creature.mesh.positions.size(); i += 3) creature.mesh.positions[i] *= 1.5f;
  c.more_nodes.push_back(std::move(creature));
  return c;
}

// The seed corpus (tests/fuzz/corpus/load_clip/): a pca_residual clip with portable targets, a raw clip,
// a clip without correctives, and a two-node clip (actor and creature).
inline std::vector<std::string> seed_clip_glbs() {
  return {gltf::encode_clip_glb(seed_clip(4, 6, "pca_residual", true)), gltf::encode_clip_glb(seed_clip(3, 4, "raw", false)),
          gltf::encode_clip_glb(seed_clip(2, 3, "", false)),
          gltf::encode_clip_glb(seed_two_node_clip())};
}

}  // namespace oris::fuzz
