// SolveReport: what `oris solve --report` writes (and the summary it prints): per frame the residuals
// of every constraint kind after step 1 and after step 2, the contour candidate chosen per curve and
// camera, iterations and milliseconds per stage; over the run, the same aggregated; how the correctives
// were stored (codec, sizes, measured errors).
#pragma once

#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "oris/importer/codec/clip_corrective_encoding.h"
#include "oris/importer/formats/capture.h"
#include "oris/importer/solve/shot_solver.h"

namespace oris::cli {

class SolveReport {
 public:
  // keep_frames: keep every frame's entry for json() (false: only the totals, so a long shot's summary
  // does not grow with it; json()'s "frames" is then empty).
  SolveReport(const importer::Capture& capture, const importer::ShotSolver& solver, std::string rig_path, std::string capture_path,
              bool keep_frames = true);

  void add(const importer::FrameSolve& frame);  // in frame order
  // After the solve: how the clip stores the correctives (the report's "correctives"; null when none)
  // and the codec options (in the provenance's options as "corrective_codec").
  void set_correctives(const importer::ClipCorrectiveSummary& summary) { correctives_ = summary; }
  void set_corrective_options(nlohmann::ordered_json options) { corrective_options_ = std::move(options); }

  // The rig, capture and options the solve used (also stored in the clip).
  nlohmann::ordered_json provenance() const;
  // The whole report (format "oris.solve_report", version 1).
  nlohmann::ordered_json json(double setup_ms, double total_s) const;
  void print_summary(const std::string& out_path, double setup_ms, double total_s) const;

 private:
  // Sums over the frames of one residual kind: count, sum of squares, max.
  struct Accumulator {
    long count = 0;
    double sum_squares = 0.0, max = 0.0;
    void add(const importer::ResidualSummary& s);
    nlohmann::ordered_json json() const;
    double rms() const;
  };
  struct KindTotals {
    Accumulator markers_px, lip_curves_px, lid_curves_px, lids_3d_mm, bundles_mm, holdout_px;
    void add(const importer::FrameResiduals& r);
    nlohmann::ordered_json json() const;
  };
  const importer::Capture& capture_;
  const importer::ShotSolver& solver_;
  std::string rig_path_, capture_path_;
  bool keep_frames_ = true;
  nlohmann::ordered_json frames_ = nlohmann::ordered_json::array();
  std::vector<int> carried_;
  KindTotals fit_totals_, final_totals_;
  importer::StageTimes time_totals_;
  int frame_count_ = 0;
  std::optional<importer::ClipCorrectiveSummary> correctives_;
  nlohmann::ordered_json corrective_options_;  // null until set
};

}  // namespace oris::cli
