#include "solve_report.h"

#include <cmath>
#include <cstdio>

using namespace oris::importer;

namespace oris::cli {

namespace {

using Json = nlohmann::ordered_json;

Json summary_json(const ResidualSummary& s) { return {{"count", s.count}, {"rms", s.rms}, {"max", s.max}}; }

Json residuals_json(const FrameResiduals& r) {
  return {{"markers_px", summary_json(r.markers_px)},     {"lip_curves_px", summary_json(r.lip_curves_px)},
          {"lid_curves_px", summary_json(r.lid_curves_px)}, {"lids_3d_mm", summary_json(r.lids_3d_mm)},
          {"bundles_mm", summary_json(r.bundles_mm)},       {"holdout_px", summary_json(r.holdout_px)}};
}

Json times_json(const StageTimes& t, double scale) {
  return {{"constraints", t.constraints_ms * scale},
          {"fit", t.fit_ms * scale},
          {"corrective", t.corrective_ms * scale},
          {"measure", t.measure_ms * scale},
          {"total", (t.constraints_ms + t.fit_ms + t.corrective_ms + t.measure_ms) * scale}};
}

}  // namespace

void SolveReport::Accumulator::add(const ResidualSummary& s) {
  count += s.count;
  sum_squares += s.rms * s.rms * s.count;
  max = std::max(max, s.max);
}

double SolveReport::Accumulator::rms() const { return count ? std::sqrt(sum_squares / static_cast<double>(count)) : 0.0; }

Json SolveReport::Accumulator::json() const { return {{"count", count}, {"rms", rms()}, {"max", max}}; }

void SolveReport::KindTotals::add(const FrameResiduals& r) {
  markers_px.add(r.markers_px);
  lip_curves_px.add(r.lip_curves_px);
  lid_curves_px.add(r.lid_curves_px);
  lids_3d_mm.add(r.lids_3d_mm);
  bundles_mm.add(r.bundles_mm);
  holdout_px.add(r.holdout_px);
}

Json SolveReport::KindTotals::json() const {
  return {{"markers_px", markers_px.json()},       {"lip_curves_px", lip_curves_px.json()},
          {"lid_curves_px", lid_curves_px.json()}, {"lids_3d_mm", lids_3d_mm.json()},
          {"bundles_mm", bundles_mm.json()},       {"holdout_px", holdout_px.json()}};
}

SolveReport::SolveReport(const Capture& capture, const ShotSolver& solver, std::string rig_path, std::string capture_path,
                         bool keep_frames)
    : capture_(capture), solver_(solver), rig_path_(std::move(rig_path)), capture_path_(std::move(capture_path)),
      keep_frames_(keep_frames) {}

void SolveReport::add(const FrameSolve& f) {
  ++frame_count_;
  if (f.carried) carried_.push_back(f.frame);
  if (keep_frames_) {
    Json frame = {{"frame", f.frame}, {"carried", f.carried}, {"fit_iterations", f.fit_iterations},
                  {"contour_iterations", f.contour_iterations}};
    Json contours = Json::array();
    for (const ContourChoiceReport& c : f.contour_choices)
      contours.push_back({{"contour", c.contour},
                          {"camera", c.camera >= 0 && c.camera < static_cast<int>(capture_.cameras.size())
                                         ? capture_.cameras[static_cast<size_t>(c.camera)].name
                                         : std::string()},
                          {"candidate", c.candidate},
                          {"silhouette_edges", c.silhouette_edges},
                          {"fixed", c.fixed}});
    frame["contours"] = contours;
    frame["residuals"] = {{"fit", residuals_json(f.fit_residuals)}, {"final", residuals_json(f.final_residuals)}};
    frame["ms"] = times_json(f.times, 1.0);
    frames_.push_back(std::move(frame));
  }
  if (!f.carried) {
    fit_totals_.add(f.fit_residuals);
    final_totals_.add(f.final_residuals);
  } else {
    fit_totals_.holdout_px.add(f.fit_residuals.holdout_px);
    final_totals_.holdout_px.add(f.final_residuals.holdout_px);
  }
  time_totals_.constraints_ms += f.times.constraints_ms;
  time_totals_.fit_ms += f.times.fit_ms;
  time_totals_.corrective_ms += f.times.corrective_ms;
  time_totals_.measure_ms += f.times.measure_ms;
}

Json SolveReport::provenance() const {
  const SolveOptions& o = solver_.options();
  Json options = {{"contours", o.contours},
                  {"fixed_contours", o.fixed_contours},
                  {"correctives", o.correctives},
                  {"contour_iterations", o.contour_iterations},
                  {"exclude_shapes", o.exclude_shapes},
                  {"holdout_markers", o.holdout_markers},
                  {"smooth", o.smooth},
                  {"weight_ridge", o.ridge},
                  {"fit_weights", {{"markers", o.fit.markers}, {"curves", o.fit.curves}, {"bundles", o.fit.bundles}}},
                  {"corrective_weights",
                   {{"laplacian", o.corrective.laplacian},
                    {"markers", o.corrective.markers},
                    {"bundles", o.corrective.bundles},
                    {"curves", o.corrective.curves},
                    {"lids", o.corrective.lids}}}};
  if (!corrective_options_.is_null()) options["corrective_codec"] = corrective_options_;
  return {{"tool", "oris solve"}, {"rig", rig_path_}, {"capture", capture_path_}, {"options", options}};
}

Json SolveReport::json(double setup_ms, double total_s) const {
  Json j;
  j["format"] = "oris.solve_report";
  j["version"] = 1;
  j["provenance"] = provenance();
  j["setup_ms"] = setup_ms;
  j["total_s"] = total_s;
  j["threads"] = solver_.options().threads;
  j["frame_count"] = frame_count_;
  j["carried_frames"] = carried_;
  j["ms_per_frame"] = times_json(time_totals_, frame_count_ ? 1.0 / frame_count_ : 0.0);
  j["residuals"] = {{"fit", fit_totals_.json()}, {"final", final_totals_.json()}};
  j["correctives"] = correctives_ ? correctives_->json() : Json();
  j["frames"] = frames_;
  return j;
}

void SolveReport::print_summary(const std::string& out_path, double setup_ms, double total_s) const {
  const double per = frame_count_ ? 1.0 / frame_count_ : 0.0;
  std::printf("%s: %d frames solved (%zu carried: nothing tracked), %.2f s (setup %.0f ms)\n", out_path.c_str(),
              frame_count_, carried_.size(), total_s, setup_ms);
  std::printf("  ms per frame (thread time): constraints %.2f, fit %.2f, corrective %.2f, measure %.2f\n",
              time_totals_.constraints_ms * per, time_totals_.fit_ms * per, time_totals_.corrective_ms * per,
              time_totals_.measure_ms * per);
  std::printf("  %-14s %12s %12s\n", "RMS residual", "step 1", "step 2");
  auto line = [](const char* name, const Accumulator& a, const Accumulator& b) {
    if (a.count) std::printf("  %-14s %12.4f %12.4f\n", name, a.rms(), b.rms());
  };
  line("markers px", fit_totals_.markers_px, final_totals_.markers_px);
  line("lip curves px", fit_totals_.lip_curves_px, final_totals_.lip_curves_px);
  line("lid curves px", fit_totals_.lid_curves_px, final_totals_.lid_curves_px);
  line("lids 3D mm", fit_totals_.lids_3d_mm, final_totals_.lids_3d_mm);
  line("bundles mm", fit_totals_.bundles_mm, final_totals_.bundles_mm);
  line("holdout px", fit_totals_.holdout_px, final_totals_.holdout_px);
  if (!correctives_) return;
  const ClipCorrectiveSummary& c = *correctives_;
  const double ratio = c.raw_bytes ? 100.0 * static_cast<double>(c.stored_bytes) / static_cast<double>(c.raw_bytes) : 0.0;
  if (c.codec == gltf::CorrectiveCodec::kRaw)
    std::printf("  correctives: raw, %zu vertices, %zu bytes\n", c.vertices, c.stored_bytes);
  else
    std::printf("  correctives: %s rank %d, %zu of %zu raw bytes (%.2f%%), max error %.4f mm (p99 %.4f, tolerance %g)\n",
                gltf::corrective_codec_name(c.codec), c.rank, c.stored_bytes, c.raw_bytes, ratio, c.max_error_mm, c.p99_error_mm,
                c.tolerance_mm);
  if (c.portable)
    std::printf("  portable: %d morph targets on %zu vertices, max error %.4f mm (p99 %.4f, tolerance %g)\n",
                c.portable_targets, c.portable_vertices, c.portable_max_error_mm, c.portable_p99_error_mm,
                c.portable_tolerance_mm);
  if (c.encode_ms > 0) std::printf("  corrective encode %.0f ms\n", c.encode_ms);
}

}  // namespace oris::cli
