// The lip-sync deformer (lip_sync_deformer.h) on ICT-FaceKit and its 1.6x wide-mouth creature over the
// ict-facecap performance (paper section 5.1, figure 10): actor and creature driven by the same facecap
// weights (the creature's shapes deformation-transferred from the actor's), the deformer applied per
// frame. With it the creature's inner-lip opening matches the actor's along the talking portion within
// 0.5 mm and the sealed stretch stays closed (under 0.2 mm) on every frame; without it neither holds.
//
// ORIS_LIP_SYNC_PICTURES=DIR also writes DIR/lip-sync-<frame>.png for three talking frames: mouth
// close-ups of the actor | the creature without the deformer | the creature with it (docs/retarget.md).
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>

#include "oris/importer/rig/creature_sculpt.h"
#include "oris/importer/retarget/deformation_transfer.h"
#include "oris/importer/core/input_error.h"
#include "oris/importer/retarget/lip_sync_deformer.h"
#include "oris/importer/formats/load_rig.h"
#include "oris/importer/formats/rig_description_io.h"
#include "oris/importer/solve/contour_correspondence.h"
#include "oris/importer/formats/weight_columns.h"
#include "oris/importer/formats/weights_csv_io.h"
#include "oris/render/camera.h"
#include "oris/render/offscreen_context.h"
#include "oris/render/overlay.h"
#include "oris/render/png.h"
#include "test_data.h"

namespace {

using namespace oris;
using namespace oris::importer;

std::string ict_rig_path() { return test::build_data_dir() + "/ict/ict.rig.json"; }
std::string facecap_path() { return test::shared_data_dir() + "/facecap/derived/facecap_weights_frames.csv"; }

struct Clip {
  LoadedRig actor = load_rig(ict_rig_path());
  BlendshapeRig creature;
  Eigen::MatrixXd weights;  // frames x #S
  std::vector<int> frames;  // the CSV's frame numbers
  std::unique_ptr<LipSyncDeformer> deformer;
  std::vector<Vertices> dv;  // per frame
  LipSyncMetrics with, without;
  std::vector<LipSyncMetrics> per_frame_without;
  double seconds = 0.0;           // all of the above
  double deformer_seconds = 0.0;  // constructing the deformer (factoring)
  double deform_seconds = 0.0;    // deform() over all frames

  Clip() {
    const auto start = std::chrono::steady_clock::now();
    const CreatureSculpt sculpt = sculpt_wide_mouth(actor.rig.neutral, actor.description, ict_rig_path());
    creature = transfer_blendshapes(actor.rig, sculpt.neutral, actor.description.fixed_vertices);
    const WeightsTable table = read_weights_csv(facecap_path());
    weights = rig_weights_from_table(table, map_weight_columns(table.names, actor.rig), actor.rig.shape_count());
    frames = table.frames;
    const auto factor_start = std::chrono::steady_clock::now();
    deformer = std::make_unique<LipSyncDeformer>(actor.rig.neutral, creature.neutral, actor.rig.triangles,
                                                 actor.description, LipSyncOptions{});
    deformer_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - factor_start).count();
    for (Eigen::Index r = 0; r < weights.rows(); ++r) {
      const int frame = frames[static_cast<size_t>(r)];
      const Vertices a = actor.rig.evaluate(weights.row(r).transpose());
      const Vertices c = creature.evaluate(weights.row(r).transpose());
      const auto deform_start = std::chrono::steady_clock::now();
      dv.push_back(deformer->deform(a, c, frame));
      deform_seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - deform_start).count();
      with.add(measure_lip_sync(*deformer, a, c + dv.back(), frame));
      per_frame_without.push_back(measure_lip_sync(*deformer, a, c, frame));
      without.add(per_frame_without.back());
    }
    seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  }
  double mm() const { return actor.rig.unit_m * 1000.0; }  // mm per rig unit
};

const Clip& clip() {
  static const Clip c;
  return c;
}

TEST(LipSyncIct, OpeningMatchesTheActorAndTheSealedStretchStaysClosed) {
  ORIS_REQUIRE_PATH(ict_rig_path());
  ORIS_REQUIRE_PATH(facecap_path());
  const Clip& c = clip();
  ASSERT_GT(c.weights.rows(), 100);
  const LipPortion p = c.deformer->threshold_portion();
  EXPECT_GT(p.s_start, 0.05);  // a 1.6x mouth: a real sealed stretch on both sides
  EXPECT_LT(p.s_end, 0.95);
  ASSERT_FALSE(c.with.talking_errors.empty());
  ASSERT_FALSE(c.with.sealed_errors.empty());
  EXPECT_LT(c.with.talking_max * c.mm(), 0.5);
  EXPECT_LT(c.with.sealed_max * c.mm(), 0.2);
  // Without the deformer (the paper's figure 10, left) the transferred shapes open the wide mouth all
  // the way to its corners and the talking portion's opening is not the actor's.
  EXPECT_GT(c.without.talking_max * c.mm(), 0.5);
  EXPECT_GT(c.without.sealed_max * c.mm(), 0.2);
  for (const Vertices& dv : c.dv) ASSERT_TRUE(dv.allFinite());
  // Checked without measure_lip_sync: the lips' middle vertices (creature s = 0.5 is actor s' = 0.5)
  // open by the actor's amount on every frame.
  const MouthCorners mouth = find_mouth_corners(c.actor.rig.neutral, c.actor.description, ict_rig_path());
  const ContourCandidate& upper =
      c.actor.description.contours.at("lip_upper").candidates.at(static_cast<size_t>(mouth.candidate));
  const ContourCandidate& lower =
      c.actor.description.contours.at("lip_lower").candidates.at(static_cast<size_t>(mouth.candidate));
  ASSERT_GE(upper.middle, 0);
  ASSERT_GE(lower.middle, 0);
  const int um = upper.vertices[static_cast<size_t>(upper.middle)],
            lm = lower.vertices[static_cast<size_t>(lower.middle)];
  const auto distance = [](const Vertices& v, int a, int b) { return (v.row(a) - v.row(b)).norm(); };
  double worst_middle = 0.0, widest = 0.0;
  for (Eigen::Index r = 0; r < c.weights.rows(); ++r) {
    const Vertices a = c.actor.rig.evaluate(c.weights.row(r).transpose());
    const Vertices deformed = c.creature.evaluate(c.weights.row(r).transpose()) + c.dv[static_cast<size_t>(r)];
    const double actor_opening = distance(a, um, lm) - distance(c.actor.rig.neutral, um, lm);
    const double creature_opening = distance(deformed, um, lm) - distance(c.creature.neutral, um, lm);
    worst_middle = std::max(worst_middle, std::abs(creature_opening - actor_opening));
    widest = std::max(widest, actor_opening);
  }
  EXPECT_GT(widest * c.mm(), 10.0);  // the performance opens the mouth
  EXPECT_LT(worst_middle * c.mm(), 0.5);
  const auto mm = [&](double v) { return message_number(v * c.mm()); };
  RecordProperty("frames", static_cast<int>(c.weights.rows()));
  RecordProperty("portion", message_number(p.s_start) + " .. " + message_number(p.s_end));
  RecordProperty("with_talking_mean_p99_max_mm",
                 mm(c.with.talking_mean) + " " + mm(c.with.talking_p99) + " " + mm(c.with.talking_max));
  RecordProperty("with_sealed_mean_p99_max_mm",
                 mm(c.with.sealed_mean) + " " + mm(c.with.sealed_p99) + " " + mm(c.with.sealed_max));
  RecordProperty("without_talking_mean_p99_max_mm",
                 mm(c.without.talking_mean) + " " + mm(c.without.talking_p99) + " " + mm(c.without.talking_max));
  RecordProperty("without_sealed_mean_p99_max_mm",
                 mm(c.without.sealed_mean) + " " + mm(c.without.sealed_p99) + " " + mm(c.without.sealed_max));
  RecordProperty("seconds", message_number(c.seconds));
  RecordProperty("deformer_seconds", message_number(c.deformer_seconds));
  RecordProperty("deform_ms_per_frame",
                 message_number(1000.0 * c.deform_seconds / static_cast<double>(c.weights.rows())));
}

// --- pictures (ORIS_LIP_SYNC_PICTURES) ---

std::vector<Eigen::Vector3d> rows(const Vertices& v, const std::vector<int>& ids) {
  std::vector<Eigen::Vector3d> out;
  for (int i : ids) out.push_back(v.row(i).transpose());
  return out;
}

// The inner lip line on `v`: the talking portion green, the sealed stretch red (creature) or all green (actor).
void draw_lip_line(render::RgbaImage& image, const render::PinholeCamera& camera, const Vertices& v,
                   const std::vector<int>& chain, const std::vector<double>& s, const LipPortion* portion) {
  const render::Rgba8 talking{80, 230, 120, 255}, sealed{240, 70, 70, 255};
  for (size_t i = 0; i + 1 < chain.size(); ++i) {
    const double mid = 0.5 * (s[i] + s[i + 1]);
    const bool in = !portion || (mid >= portion->s_start && mid <= portion->s_end);
    const std::vector<Eigen::Vector2d> seg = {render::project(camera.projection, v.row(chain[i]).transpose()),
                                              render::project(camera.projection, v.row(chain[i + 1]).transpose())};
    render::draw_polyline(image, seg, 1.6, in ? talking : sealed);
  }
}

// The side-by-side pictures of docs/retarget.md (actor | creature without | creature with the deformer),
// written to $ORIS_LIP_SYNC_PICTURES (docs/images when regenerating them) or a scratch folder. The
// deformer must visibly change the creature's mouth in every picture.
TEST(LipSyncIct, Pictures) {
  const char* env_dir = std::getenv("ORIS_LIP_SYNC_PICTURES");
  const std::string dir = env_dir && *env_dir ? std::string(env_dir)
                                              : (std::filesystem::temp_directory_path() / "oris_lip_sync_pictures").string();
  std::filesystem::create_directories(dir);
  ORIS_REQUIRE_PATH(ict_rig_path());
  ORIS_REQUIRE_PATH(facecap_path());
  const Clip& c = clip();
  const RigDescription& desc = c.actor.description;
  const MouthCorners mouth = find_mouth_corners(c.actor.rig.neutral, desc, ict_rig_path());
  const ContourCandidate& upper = desc.contours.at("lip_upper").candidates.at(static_cast<size_t>(mouth.candidate));
  const ContourCandidate& lower = desc.contours.at("lip_lower").candidates.at(static_cast<size_t>(mouth.candidate));
  const std::vector<double> su = chain_parameter(c.creature.neutral, upper),
                            sl = chain_parameter(c.creature.neutral, lower);

  // Three talking frames: the worst one without the deformer, and the frames at 1/4 and 1/2 of the
  // clip's ranking by that error (each at least 30 frames from the others).
  std::vector<size_t> order(c.per_frame_without.size());
  for (size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::sort(order.begin(), order.end(), [&](size_t a, size_t b) {
    return c.per_frame_without[a].talking_max > c.per_frame_without[b].talking_max;
  });
  std::vector<size_t> picked;
  for (size_t rank : {size_t{0}, order.size() / 4, order.size() / 2})
    for (size_t k = rank; k < order.size(); ++k)
      if (std::all_of(picked.begin(), picked.end(),
                      [&](size_t p) { return std::max(p, order[k]) - std::min(p, order[k]) >= 30; })) {
        picked.push_back(order[k]);
        break;
      }
  std::sort(picked.begin(), picked.end());

  const int w = 200, h = 200;
  render::OffscreenContext gl(w, h);
  render::ShadedStyle style;
  style.background = {34, 38, 46, 255};
  std::vector<int> lips(upper.vertices);
  lips.insert(lips.end(), lower.vertices.begin(), lower.vertices.end());
  for (size_t r : picked) {
    const Eigen::VectorXd wr = c.weights.row(static_cast<Eigen::Index>(r)).transpose();
    const Vertices actor = c.actor.rig.evaluate(wr), creature = c.creature.evaluate(wr);
    const Vertices deformed = creature + c.dv[r];
    const LipPortion portion = c.deformer->portion(c.frames[r]);
    const render::PinholeCamera actor_camera =
        render::frame_points(rows(actor, lips), -Eigen::Vector3d::UnitZ(), Eigen::Vector3d::UnitY(), w, h, 25.0, 0.35);
    const render::PinholeCamera creature_camera = render::frame_points(rows(creature, lips), -Eigen::Vector3d::UnitZ(),
                                                                       Eigen::Vector3d::UnitY(), w, h, 25.0, 0.2);
    render::RgbaImage panels[3] = {gl.render_shaded(actor, c.actor.rig.triangles, actor_camera, style),
                                   gl.render_shaded(creature, c.actor.rig.triangles, creature_camera, style),
                                   gl.render_shaded(deformed, c.actor.rig.triangles, creature_camera, style)};
    draw_lip_line(panels[0], actor_camera, actor, upper.vertices, su, nullptr);
    draw_lip_line(panels[0], actor_camera, actor, lower.vertices, sl, nullptr);
    for (int k = 1; k < 3; ++k) {
      const Vertices& v = k == 1 ? creature : deformed;
      draw_lip_line(panels[k], creature_camera, v, upper.vertices, su, &portion);
      draw_lip_line(panels[k], creature_camera, v, lower.vertices, sl, &portion);
    }
    const char* titles[3] = {"actor", "creature, no deformer", "creature + lip-sync"};
    render::RgbaImage out(3 * w, h);
    for (int k = 0; k < 3; ++k) {
      render::draw_text(panels[k], {6, 6}, titles[k], 1.2, {235, 235, 235, 255});
      for (int y = 0; y < h; ++y) std::copy(panels[k].at(0, y), panels[k].at(0, y) + 4 * w, out.at(k * w, y));
    }
    // Pixels where the creature with and without the deformer differ by more than 16/255 in a channel.
    size_t changed = 0;
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x)
        for (int ch = 0; ch < 3; ++ch)
          if (std::abs(int{panels[1].at(x, y)[ch]} - int{panels[2].at(x, y)[ch]}) > 16) {
            ++changed;
            break;
          }
    EXPECT_GT(changed, static_cast<size_t>(w * h / 200)) << "frame " << c.frames[r] << ": the deformer changed "
                                                          << changed << " pixels of the mouth close-up";
    const std::string name = dir + "/lip-sync-" + std::to_string(c.frames[r]) + ".png";
    render::write_png(out, name);
    EXPECT_GT(std::filesystem::file_size(name), 0u) << name;
    RecordProperty("picture_" + std::to_string(c.frames[r]), name);
  }
  EXPECT_EQ(picked.size(), 3u);
}

}  // namespace
