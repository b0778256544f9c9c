// The C API (sdk/include/oris/oris.h) on a small clip written with encode_clip_glb: info and names as
// written, every function refusing bad arguments with the documented status and a message (never a
// crash, outputs untouched), frames equal to the C++ Player's on the same clip, strided buffers, and
// overrides acting as the C++ overrides do. The header also compiles as C99 (c_api_header_c99.c).
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <fstream>
#include <limits>
#include <string>
#include <vector>

#include "oris/gltf/clip.h"
#include "oris/loader/load_clip.h"
#include "oris/oris.h"
#include "oris/runtime/player.h"
#include "temp_dir.h"

extern "C" int oris_c99_smoke(void);

namespace {

constexpr int kOrigin = 10, kStart = 12, kFrames = 4, kGrid = 3;  // (kGrid + 1)^2 vertices
constexpr double kFps = 24.0;

// A grid in z = 0 (1 cm spacing), targets "jawOpen" (lifts x > 0 in z) and "eyeBlink_L" (moves vertex 5
// in y), weights per frame, raw correctives on vertices 1 and 6.
oris::gltf::Clip small_clip() {
  oris::gltf::Clip clip;
  clip.fps = kFps;
  clip.time_origin_frame = kOrigin;
  clip.start_frame = kStart;
  clip.frame_count = kFrames;
  auto& m = clip.mesh;
  m.name = "actor";
  const int n = kGrid;
  for (int y = 0; y <= n; ++y)
    for (int x = 0; x <= n; ++x) m.positions.insert(m.positions.end(), {0.01f * x, 0.01f * y, 0.0f});
  for (int y = 0; y < n; ++y)
    for (int x = 0; x < n; ++x) {
      const uint32_t a = uint32_t(y * (n + 1) + x), b = a + 1, c = a + uint32_t(n + 1), d = c + 1;
      m.indices.insert(m.indices.end(), {a, b, d, a, d, c});
    }
  const size_t v = m.vertex_count();
  m.target_names = {"jawOpen", "eyeBlink_L"};
  m.target_deltas.assign(2, std::vector<float>(3 * v, 0.0f));
  for (size_t i = 0; i < v; ++i)
    if (m.positions[3 * i] > 0) m.target_deltas[0][3 * i + 2] = 0.004f * float(i % 3 + 1);
  m.target_deltas[1][3 * 5 + 1] = -0.003f;
  for (int f = 0; f < kFrames; ++f) clip.weights.insert(clip.weights.end(), {0.2f * float(f + 1), 0.5f - 0.1f * float(f)});
  oris::gltf::ClipCorrectives c;
  c.codec = oris::gltf::CorrectiveCodec::kRaw;
  c.vertices = {1, 6};
  for (int f = 0; f < kFrames; ++f) c.deltas.insert(c.deltas.end(), {0.001f * f, 0, 0, 0, 0.0005f, -0.0002f * f});
  clip.correctives = c;
  return clip;
}

const std::string& clip_bytes() {
  static const std::string bytes = oris::gltf::encode_clip_glb(small_clip());
  return bytes;
}

struct ClipHandle {
  oris_clip* clip = nullptr;
  ~ClipHandle() { oris_clip_destroy(clip); }
};
struct PlayerHandle {
  oris_player* player = nullptr;
  ~PlayerHandle() { oris_player_destroy(player); }
};

oris_clip* load(ClipHandle& h) {
  EXPECT_EQ(oris_clip_load_memory(clip_bytes().data(), clip_bytes().size(), &h.clip), ORIS_OK) << oris_last_error();
  return h.clip;
}

// `call` returns `want` and leaves a message.
#define EXPECT_STATUS(call, want)                          \
  do {                                                     \
    const oris_status got_ = (call);                       \
    EXPECT_EQ(got_, want) << #call << ": " << oris_status_name(got_); \
    EXPECT_GT(std::strlen(oris_last_error()), 0u) << #call; \
  } while (0)

size_t vertex_count() { return size_t(kGrid + 1) * (kGrid + 1); }

// The C++ Player's packed positions and normals at `time_s`.
void cpp_frame(double time_s, std::vector<float>* p, std::vector<float>* n, bool correctives = true) {
  oris::runtime::Player player(oris::loader::load_clip_from_memory(clip_bytes(), "c_api_test"), 0);
  player.set_correctives_enabled(correctives);
  p->assign(3 * vertex_count(), 0.0f);
  n->assign(3 * vertex_count(), 0.0f);
  ASSERT_TRUE(player.evaluate(time_s, oris::runtime::StridedSpan<float>::packed(*p),
                              oris::runtime::StridedSpan<float>::packed(*n)));
}

TEST(CApi, HeaderIsC99AndCallableFromC) { EXPECT_EQ(oris_c99_smoke(), 0); }

TEST(CApi, VersionAndStatusNames) {
  EXPECT_STREQ(oris_version(), "0.1.0");
  EXPECT_STREQ(oris_status_name(ORIS_OK), "ORIS_OK");
  EXPECT_STREQ(oris_status_name(ORIS_ERROR_NOT_FOUND), "ORIS_ERROR_NOT_FOUND");
  oris_status unknown;  // what a C caller can store: any int (a C++ cast would be undefined)
  const int bits = 99;
  static_assert(sizeof unknown == sizeof bits);
  std::memcpy(&unknown, &bits, sizeof bits);
  EXPECT_STREQ(oris_status_name(unknown), "unknown");
}

TEST(CApi, InfoAndNamesAreWhatTheClipHolds) {
  ClipHandle h;
  ASSERT_NE(load(h), nullptr);
  EXPECT_STREQ(oris_last_error(), "");
  oris_clip_info info;
  ASSERT_EQ(oris_clip_get_info(h.clip, &info), ORIS_OK);
  EXPECT_EQ(info.fps, kFps);
  EXPECT_EQ(info.time_origin_frame, kOrigin);
  EXPECT_EQ(info.start_frame, kStart);
  EXPECT_EQ(info.frame_count, kFrames);
  EXPECT_EQ(info.last_frame, kStart + kFrames - 1);
  EXPECT_DOUBLE_EQ(info.start_time_s, (kStart - kOrigin) / kFps);
  EXPECT_DOUBLE_EQ(info.end_time_s, (kStart + kFrames - 1 - kOrigin) / kFps);
  ASSERT_EQ(info.node_count, 1u);

  oris_node_info node;
  ASSERT_EQ(oris_clip_get_node_info(h.clip, 0, &node), ORIS_OK);
  EXPECT_EQ(node.vertex_count, vertex_count());
  EXPECT_EQ(node.triangle_count, 2u * kGrid * kGrid);
  EXPECT_EQ(node.target_count, 2u);
  EXPECT_EQ(node.corrective_vertex_count, 2u);

  uint32_t index = 99;
  ASSERT_EQ(oris_clip_find_node(h.clip, "actor", &index), ORIS_OK);
  EXPECT_EQ(index, 0u);
  size_t length = 0;
  ASSERT_EQ(oris_clip_get_node_name(h.clip, 0, nullptr, 0, &length), ORIS_OK);  // a size query
  EXPECT_EQ(length, 5u);
  char name[16];
  ASSERT_EQ(oris_clip_get_node_name(h.clip, 0, name, sizeof name, &length), ORIS_OK);
  EXPECT_STREQ(name, "actor");
  ASSERT_EQ(oris_clip_get_target_name(h.clip, 0, 1, name, sizeof name, nullptr), ORIS_OK);
  EXPECT_STREQ(name, "eyeBlink_L");

  const oris::gltf::Clip written = small_clip();
  std::vector<uint32_t> triangles(written.mesh.indices.size());
  ASSERT_EQ(oris_clip_copy_triangles(h.clip, 0, triangles.data(), triangles.size()), ORIS_OK);
  EXPECT_EQ(triangles, written.mesh.indices);
  std::vector<float> neutral(3 * vertex_count());
  ASSERT_EQ(oris_clip_copy_neutral_positions(h.clip, 0, neutral.data(), 0, neutral.size() * sizeof(float)), ORIS_OK);
  EXPECT_EQ(neutral, written.mesh.positions);
}

TEST(CApi, LoadsFromAFileAndReportsIoAndBadFiles) {
  const auto dir = oris::test::fresh_temp_dir("c_api");
  const std::string path = (dir / "clip.glb").string();
  {
    std::ofstream out(path, std::ios::binary);
    out << clip_bytes();
  }
  ClipHandle good;
  ASSERT_EQ(oris_clip_load_file(path.c_str(), &good.clip), ORIS_OK) << oris_last_error();

  oris_clip* clip = nullptr;
  const std::string missing = (dir / "missing.glb").string();
  EXPECT_EQ(oris_clip_load_file(missing.c_str(), &clip), ORIS_ERROR_IO);
  EXPECT_NE(std::string(oris_last_error()).find("missing.glb"), std::string::npos) << oris_last_error();
  EXPECT_EQ(clip, nullptr);

  const std::string garbage = (dir / "garbage.glb").string();
  {
    std::ofstream out(garbage, std::ios::binary);
    out << "glTF but not really";
  }
  EXPECT_EQ(oris_clip_load_file(garbage.c_str(), &clip), ORIS_ERROR_BAD_FILE);
  EXPECT_NE(std::string(oris_last_error()).find("garbage.glb"), std::string::npos) << oris_last_error();
  EXPECT_EQ(clip, nullptr);

  const std::string half = clip_bytes().substr(0, clip_bytes().size() / 2);
  EXPECT_EQ(oris_clip_load_memory(half.data(), half.size(), &clip), ORIS_ERROR_BAD_FILE);
  EXPECT_GT(std::strlen(oris_last_error()), 0u);
  EXPECT_EQ(oris_clip_load_memory(half.data(), 0, &clip), ORIS_ERROR_BAD_FILE);
  EXPECT_EQ(clip, nullptr);
  std::filesystem::remove_all(dir);
}

TEST(CApi, BadArgumentsGiveTheirStatusAndAMessage) {
  ClipHandle h;
  ASSERT_NE(load(h), nullptr);
  oris_clip* no_clip = nullptr;
  oris_clip_info info;
  oris_node_info node_info;
  uint32_t index = 7;
  char name[4] = {'x', 0, 0, 0};
  size_t length = 0;
  std::vector<uint32_t> triangles(3);
  std::vector<float> buffer(3 * vertex_count(), -1.0f);

  EXPECT_STATUS(oris_clip_load_file(nullptr, &no_clip), ORIS_ERROR_INVALID_ARGUMENT);
  EXPECT_STATUS(oris_clip_load_file("x.glb", nullptr), ORIS_ERROR_INVALID_ARGUMENT);
  EXPECT_STATUS(oris_clip_load_memory(nullptr, 10, &no_clip), ORIS_ERROR_INVALID_ARGUMENT);
  EXPECT_STATUS(oris_clip_load_memory(clip_bytes().data(), clip_bytes().size(), nullptr), ORIS_ERROR_INVALID_ARGUMENT);
  EXPECT_EQ(no_clip, nullptr);

  EXPECT_STATUS(oris_clip_get_info(nullptr, &info), ORIS_ERROR_INVALID_ARGUMENT);
  EXPECT_STATUS(oris_clip_get_info(h.clip, nullptr), ORIS_ERROR_INVALID_ARGUMENT);
  EXPECT_STATUS(oris_clip_get_node_info(nullptr, 0, &node_info), ORIS_ERROR_INVALID_ARGUMENT);
  EXPECT_STATUS(oris_clip_get_node_info(h.clip, 1, &node_info), ORIS_ERROR_NOT_FOUND);
  EXPECT_STATUS(oris_clip_get_node_info(h.clip, 0, nullptr), ORIS_ERROR_INVALID_ARGUMENT);
  EXPECT_STATUS(oris_clip_find_node(nullptr, "actor", &index), ORIS_ERROR_INVALID_ARGUMENT);
  EXPECT_STATUS(oris_clip_find_node(h.clip, nullptr, &index), ORIS_ERROR_INVALID_ARGUMENT);
  EXPECT_STATUS(oris_clip_find_node(h.clip, "actor", nullptr), ORIS_ERROR_INVALID_ARGUMENT);
  EXPECT_STATUS(oris_clip_find_node(h.clip, "creature", &index), ORIS_ERROR_NOT_FOUND);
  EXPECT_EQ(index, 7u);

  EXPECT_STATUS(oris_clip_get_node_name(nullptr, 0, name, sizeof name, &length), ORIS_ERROR_INVALID_ARGUMENT);
  EXPECT_STATUS(oris_clip_get_node_name(h.clip, 3, name, sizeof name, &length), ORIS_ERROR_NOT_FOUND);
  EXPECT_STATUS(oris_clip_get_node_name(h.clip, 0, nullptr, 8, &length), ORIS_ERROR_INVALID_ARGUMENT);
  EXPECT_STATUS(oris_clip_get_node_name(h.clip, 0, name, sizeof name, &length), ORIS_ERROR_BUFFER_TOO_SMALL);  // "actor" + NUL
  EXPECT_EQ(length, 5u);
  EXPECT_STREQ(name, "x");
  EXPECT_STATUS(oris_clip_get_node_name(h.clip, 0, nullptr, 0, nullptr), ORIS_ERROR_BUFFER_TOO_SMALL);
  EXPECT_STATUS(oris_clip_get_target_name(h.clip, 0, 2, name, sizeof name, &length), ORIS_ERROR_NOT_FOUND);
  EXPECT_STATUS(oris_clip_get_target_name(h.clip, 1, 0, name, sizeof name, &length), ORIS_ERROR_NOT_FOUND);
  EXPECT_STATUS(oris_clip_get_target_name(nullptr, 0, 0, name, sizeof name, &length), ORIS_ERROR_INVALID_ARGUMENT);
  EXPECT_STATUS(oris_clip_get_target_name(h.clip, 0, 0, name, 4, &length), ORIS_ERROR_BUFFER_TOO_SMALL);  // "jawOpen"

  EXPECT_STATUS(oris_clip_copy_triangles(nullptr, 0, triangles.data(), 3), ORIS_ERROR_INVALID_ARGUMENT);
  EXPECT_STATUS(oris_clip_copy_triangles(h.clip, 0, nullptr, 100), ORIS_ERROR_INVALID_ARGUMENT);
  EXPECT_STATUS(oris_clip_copy_triangles(h.clip, 2, triangles.data(), 3), ORIS_ERROR_NOT_FOUND);
  EXPECT_STATUS(oris_clip_copy_triangles(h.clip, 0, triangles.data(), 3), ORIS_ERROR_BUFFER_TOO_SMALL);
  EXPECT_STATUS(oris_clip_copy_neutral_positions(h.clip, 0, buffer.data(), 12, 12 * vertex_count() - 1),
         ORIS_ERROR_BUFFER_TOO_SMALL);
  EXPECT_STATUS(oris_clip_copy_neutral_positions(h.clip, 0, buffer.data(), 8, 1000), ORIS_ERROR_INVALID_ARGUMENT);
  EXPECT_STATUS(oris_clip_copy_neutral_positions(h.clip, 0, nullptr, 12, 1000), ORIS_ERROR_INVALID_ARGUMENT);
  EXPECT_STATUS(oris_clip_copy_neutral_positions(nullptr, 0, buffer.data(), 12, 1000), ORIS_ERROR_INVALID_ARGUMENT);

  oris_player* player = nullptr;
  EXPECT_STATUS(oris_player_create(nullptr, "actor", &player), ORIS_ERROR_INVALID_ARGUMENT);
  EXPECT_STATUS(oris_player_create(h.clip, nullptr, &player), ORIS_ERROR_INVALID_ARGUMENT);
  EXPECT_STATUS(oris_player_create(h.clip, "actor", nullptr), ORIS_ERROR_INVALID_ARGUMENT);
  EXPECT_STATUS(oris_player_create(h.clip, "creature", &player), ORIS_ERROR_NOT_FOUND);
  EXPECT_EQ(player, nullptr);

  PlayerHandle p;
  ASSERT_EQ(oris_player_create(h.clip, "actor", &p.player), ORIS_OK);
  const size_t bytes = buffer.size() * sizeof(float);
  std::vector<float> normals(buffer.size(), -1.0f);
  EXPECT_STATUS(oris_player_evaluate(nullptr, 0.1, buffer.data(), 0, bytes, nullptr, 0, 0), ORIS_ERROR_INVALID_ARGUMENT);
  EXPECT_STATUS(oris_player_evaluate(p.player, std::nan(""), buffer.data(), 0, bytes, nullptr, 0, 0),
         ORIS_ERROR_INVALID_ARGUMENT);
  EXPECT_STATUS(oris_player_evaluate(p.player, std::numeric_limits<double>::infinity(), buffer.data(), 0, bytes, nullptr, 0, 0),
         ORIS_ERROR_INVALID_ARGUMENT);
  EXPECT_STATUS(oris_player_evaluate(p.player, 0.1, nullptr, 0, bytes, nullptr, 0, 0), ORIS_ERROR_INVALID_ARGUMENT);
  EXPECT_STATUS(oris_player_evaluate(p.player, 0.1, buffer.data(), 0, bytes - 4, nullptr, 0, 0), ORIS_ERROR_BUFFER_TOO_SMALL);
  EXPECT_STATUS(oris_player_evaluate(p.player, 0.1, buffer.data(), 13, 10000, nullptr, 0, 0), ORIS_ERROR_INVALID_ARGUMENT);
  EXPECT_STATUS(oris_player_evaluate(p.player, 0.1, buffer.data(), 4, 10000, nullptr, 0, 0), ORIS_ERROR_INVALID_ARGUMENT);
  EXPECT_STATUS(oris_player_evaluate(p.player, 0.1, reinterpret_cast<float*>(reinterpret_cast<char*>(buffer.data()) + 1), 0,
                              bytes - 4, nullptr, 0, 0),
         ORIS_ERROR_INVALID_ARGUMENT);
  EXPECT_STATUS(oris_player_evaluate(p.player, 0.1, buffer.data(), 0, bytes, normals.data(), 0, bytes - 1),
         ORIS_ERROR_BUFFER_TOO_SMALL);
  std::vector<float> shared(6 * vertex_count(), -1.0f);  // normals one vertex after the positions: overlapping
  EXPECT_STATUS(oris_player_evaluate(p.player, 0.1, shared.data(), 0, bytes, shared.data() + 3, 0, bytes),
                ORIS_ERROR_INVALID_ARGUMENT);
  for (float x : shared) EXPECT_EQ(x, -1.0f);
  EXPECT_STATUS(oris_player_evaluate(p.player, 0.1, buffer.data(), static_cast<size_t>(-4), bytes, nullptr, 0, 0),
         ORIS_ERROR_INVALID_ARGUMENT);  // a stride whose extent overflows
  for (float x : buffer) EXPECT_EQ(x, -1.0f);  // untouched by every refusal
  for (float x : normals) EXPECT_EQ(x, -1.0f);

  std::vector<float> weights(2);
  EXPECT_STATUS(oris_player_copy_weights(nullptr, weights.data(), 2), ORIS_ERROR_INVALID_ARGUMENT);
  EXPECT_STATUS(oris_player_copy_weights(p.player, nullptr, 2), ORIS_ERROR_INVALID_ARGUMENT);
  EXPECT_STATUS(oris_player_copy_weights(p.player, weights.data(), 1), ORIS_ERROR_BUFFER_TOO_SMALL);
  EXPECT_STATUS(oris_player_set_correctives_enabled(nullptr, 1), ORIS_ERROR_INVALID_ARGUMENT);
  EXPECT_STATUS(oris_player_set_corrective_amount(nullptr, 0.5), ORIS_ERROR_INVALID_ARGUMENT);
  EXPECT_STATUS(oris_player_set_corrective_amount(p.player, 1.5), ORIS_ERROR_INVALID_ARGUMENT);
  EXPECT_STATUS(oris_player_set_corrective_amount(p.player, std::nan("")), ORIS_ERROR_INVALID_ARGUMENT);

  oris_weight_override o = oris_weight_override_default("jawOpen");
  uint32_t count = 9;
  EXPECT_STATUS(oris_player_add_weight_override(nullptr, &o), ORIS_ERROR_INVALID_ARGUMENT);
  EXPECT_STATUS(oris_player_add_weight_override(p.player, nullptr), ORIS_ERROR_INVALID_ARGUMENT);
  o.target = nullptr;
  EXPECT_STATUS(oris_player_add_weight_override(p.player, &o), ORIS_ERROR_INVALID_ARGUMENT);
  o.target = "mouthSmile_X";
  EXPECT_STATUS(oris_player_add_weight_override(p.player, &o), ORIS_ERROR_NOT_FOUND);
  EXPECT_NE(std::string(oris_last_error()).find("mouthSmile_X"), std::string::npos) << oris_last_error();
  o = oris_weight_override_default("jawOpen");
  const int bad_mode = 17;  // a C caller's int in the enum
  std::memcpy(&o.mode, &bad_mode, sizeof bad_mode);
  EXPECT_STATUS(oris_player_add_weight_override(p.player, &o), ORIS_ERROR_INVALID_ARGUMENT);
  o = oris_weight_override_default("jawOpen");
  o.fade_in = -1;
  EXPECT_STATUS(oris_player_add_weight_override(p.player, &o), ORIS_ERROR_INVALID_ARGUMENT);
  o = oris_weight_override_default("jawOpen");
  o.value = std::numeric_limits<double>::infinity();
  EXPECT_STATUS(oris_player_add_weight_override(p.player, &o), ORIS_ERROR_INVALID_ARGUMENT);
  o = oris_weight_override_default("jawOpen");
  o.has_frames = 1;
  o.first_frame = 14;
  o.last_frame = 13;
  EXPECT_STATUS(oris_player_add_weight_override(p.player, &o), ORIS_ERROR_INVALID_ARGUMENT);
  ASSERT_EQ(oris_player_get_override_count(p.player, &count), ORIS_OK);
  EXPECT_EQ(count, 0u);  // every refused override left nothing behind
  EXPECT_STATUS(oris_player_get_override_count(nullptr, &count), ORIS_ERROR_INVALID_ARGUMENT);
  EXPECT_STATUS(oris_player_get_override_count(p.player, nullptr), ORIS_ERROR_INVALID_ARGUMENT);
  EXPECT_STATUS(oris_player_clear_overrides(nullptr), ORIS_ERROR_INVALID_ARGUMENT);

  // A good call clears the message.
  ASSERT_EQ(oris_clip_get_info(h.clip, &info), ORIS_OK);
  EXPECT_STREQ(oris_last_error(), "");
}

TEST(CApi, FramesEqualTheCppPlayersIncludingBetweenSamplesAndInAnInterleavedBuffer) {
  ClipHandle h;
  ASSERT_NE(load(h), nullptr);
  PlayerHandle p;
  ASSERT_EQ(oris_player_create(h.clip, "actor", &p.player), ORIS_OK);
  const size_t v = vertex_count();
  struct Vertex {
    float position[3], normal[3], uv[2];
  };
  for (double time_s : {0.0, (kStart - kOrigin) / kFps, (kStart + 1.5 - kOrigin) / kFps, 10.0}) {
    std::vector<float> want_p, want_n;
    cpp_frame(time_s, &want_p, &want_n);
    std::vector<float> got_p(3 * v), got_n(3 * v);
    ASSERT_EQ(oris_player_evaluate(p.player, time_s, got_p.data(), 0, got_p.size() * 4, got_n.data(), 12,
                                   got_n.size() * 4),
              ORIS_OK)
        << oris_last_error();
    EXPECT_EQ(got_p, want_p) << "t = " << time_s;
    EXPECT_EQ(got_n, want_n) << "t = " << time_s;

    std::vector<Vertex> interleaved(v, Vertex{{9, 9, 9}, {9, 9, 9}, {7, 7}});
    ASSERT_EQ(oris_player_evaluate(p.player, time_s, interleaved[0].position, sizeof(Vertex), sizeof(Vertex) * v,
                                   interleaved[0].normal, sizeof(Vertex), sizeof(Vertex) * v - 12),
              ORIS_OK)
        << oris_last_error();
    for (size_t i = 0; i < v; ++i)
      for (int c = 0; c < 3; ++c) {
        EXPECT_EQ(interleaved[i].position[c], want_p[3 * i + c]);
        EXPECT_EQ(interleaved[i].normal[c], want_n[3 * i + c]);
      }
    for (const Vertex& x : interleaved) EXPECT_TRUE(x.uv[0] == 7 && x.uv[1] == 7);  // the rest untouched
  }
  // Sample 1 (a whole frame): the weights are the clip's.
  std::vector<float> weights(2);
  std::vector<float> p3(3 * v);
  ASSERT_EQ(oris_player_evaluate(p.player, (kStart + 1 - kOrigin) / kFps, p3.data(), 0, p3.size() * 4, nullptr, 0, 0),
            ORIS_OK);
  ASSERT_EQ(oris_player_copy_weights(p.player, weights.data(), weights.size()), ORIS_OK);
  EXPECT_FLOAT_EQ(weights[0], 0.4f);
  EXPECT_FLOAT_EQ(weights[1], 0.4f);
}

TEST(CApi, CorrectivesOffAndAmountScaleTheCorrectiveVertices) {
  ClipHandle h;
  ASSERT_NE(load(h), nullptr);
  PlayerHandle p;
  ASSERT_EQ(oris_player_create(h.clip, "actor", &p.player), ORIS_OK);
  const double t = (kStart + 3 - kOrigin) / kFps;  // sample 3: vertex 1 corrected by (3 mm, 0, 0)
  const size_t v = vertex_count();
  std::vector<float> on(3 * v), off(3 * v), half(3 * v), want_p, want_n;
  ASSERT_EQ(oris_player_evaluate(p.player, t, on.data(), 0, on.size() * 4, nullptr, 0, 0), ORIS_OK);
  ASSERT_EQ(oris_player_set_correctives_enabled(p.player, 0), ORIS_OK);
  ASSERT_EQ(oris_player_evaluate(p.player, t, off.data(), 0, off.size() * 4, nullptr, 0, 0), ORIS_OK);
  cpp_frame(t, &want_p, &want_n, false);
  EXPECT_EQ(off, want_p);
  EXPECT_NEAR(on[3 * 1] - off[3 * 1], 0.003f, 1e-7);
  ASSERT_EQ(oris_player_set_correctives_enabled(p.player, 1), ORIS_OK);
  ASSERT_EQ(oris_player_set_corrective_amount(p.player, 0.5), ORIS_OK);
  ASSERT_EQ(oris_player_evaluate(p.player, t, half.data(), 0, half.size() * 4, nullptr, 0, 0), ORIS_OK);
  EXPECT_NEAR(half[3 * 1] - off[3 * 1], 0.0015f, 1e-7);
  EXPECT_NEAR(half[3 * 6 + 1] - off[3 * 6 + 1], 0.00025f, 1e-7);
}

TEST(CApi, WeightOverridesActAsTheCppOverrides) {
  ClipHandle h;
  ASSERT_NE(load(h), nullptr);
  PlayerHandle p;
  ASSERT_EQ(oris_player_create(h.clip, "actor", &p.player), ORIS_OK);
  const size_t v = vertex_count();
  std::vector<float> positions(3 * v), weights(2);
  const auto weights_at = [&](int frame) {
    EXPECT_EQ(oris_player_evaluate(p.player, (frame - kOrigin) / kFps, positions.data(), 0, positions.size() * 4,
                                   nullptr, 0, 0),
              ORIS_OK)
        << oris_last_error();
    EXPECT_EQ(oris_player_copy_weights(p.player, weights.data(), 2), ORIS_OK);
    return weights;
  };
  oris_weight_override jaw = oris_weight_override_default("jawOpen");
  jaw.value = 0.9;  // replace with 0.9 on frames 13 .. 14
  jaw.has_frames = 1;
  jaw.first_frame = 13;
  jaw.last_frame = 14;
  ASSERT_EQ(oris_player_add_weight_override(p.player, &jaw), ORIS_OK) << oris_last_error();
  oris_weight_override blink = oris_weight_override_default("eyeBlink_L");
  blink.mode = ORIS_OVERRIDE_MUTE;
  blink.amount = 0.5;  // everywhere: half the weight
  ASSERT_EQ(oris_player_add_weight_override(p.player, &blink), ORIS_OK) << oris_last_error();
  uint32_t count = 0;
  ASSERT_EQ(oris_player_get_override_count(p.player, &count), ORIS_OK);
  EXPECT_EQ(count, 2u);

  EXPECT_FLOAT_EQ(weights_at(12)[0], 0.2f);  // outside the frames: the clip's
  EXPECT_FLOAT_EQ(weights[1], 0.25f);
  EXPECT_FLOAT_EQ(weights_at(13)[0], 0.9f);
  EXPECT_FLOAT_EQ(weights[1], 0.2f);
  EXPECT_FLOAT_EQ(weights_at(15)[0], 0.8f);

  // The same as the C++ player with the same overrides.
  oris::runtime::Player cpp(oris::loader::load_clip_from_memory(clip_bytes(), "c_api_test"), 0);
  oris::Overrides o;
  oris::WeightOverride a;
  a.target = "jawOpen";
  a.value = 0.9;
  a.frames = std::array<int, 2>{13, 14};
  oris::WeightOverride b;
  b.target = "eyeBlink_L";
  b.mode = oris::OverrideMode::kMute;
  b.amount = 0.5;
  o.layers.push_back({"layer", "", {a, b}});
  std::string error;
  ASSERT_TRUE(cpp.set_overrides(o, &error)) << error;
  std::vector<float> want(3 * v);
  const double t = (13.5 - kOrigin) / kFps;
  ASSERT_TRUE(cpp.evaluate(t, oris::runtime::StridedSpan<float>::packed(want)));
  ASSERT_EQ(oris_player_evaluate(p.player, t, positions.data(), 0, positions.size() * 4, nullptr, 0, 0), ORIS_OK);
  EXPECT_EQ(positions, want);

  ASSERT_EQ(oris_player_clear_overrides(p.player), ORIS_OK);
  ASSERT_EQ(oris_player_get_override_count(p.player, &count), ORIS_OK);
  EXPECT_EQ(count, 0u);
  EXPECT_FLOAT_EQ(weights_at(13)[0], 0.4f);
  EXPECT_FLOAT_EQ(weights[1], 0.4f);
}

TEST(CApi, APlayerOutlivesItsClipHandle) {
  ClipHandle h;
  ASSERT_NE(load(h), nullptr);
  PlayerHandle p;
  ASSERT_EQ(oris_player_create(h.clip, "actor", &p.player), ORIS_OK);
  oris_clip_destroy(h.clip);
  h.clip = nullptr;
  std::vector<float> positions(3 * vertex_count()), want_p, want_n;
  ASSERT_EQ(oris_player_evaluate(p.player, 0.2, positions.data(), 0, positions.size() * 4, nullptr, 0, 0), ORIS_OK);
  cpp_frame(0.2, &want_p, &want_n);
  EXPECT_EQ(positions, want_p);
}

}  // namespace
