// LipSyncDeformer: the paper's lip-sync deformer (section 5.1) for a creature whose mouth is wider than
// the actor's: an extra out-of-subspace dV on top of the creature's pose that gives the talking portion
// of its inner lip line the actor's lip opening and keeps the rest sealed (CorrectiveSolver on the mouth
// region, factored once per creature). Units: rig units, #V x 3 (actor and creature alike); s is the
// inner-lip chains' contour parameter (0 at the -X corner, 0.5 at the middle, 1 at the +X corner).
// Threads: deform(), portion() and measure_lip_sync() are const: any number may run at once on one
// deformer. Errors: InputError (a description without lip contours, sizes, options; the end-points
// file and field). The energy, talking portion and correspondence: docs/retarget.md, "The lip-sync deformer".
#pragma once

#include <Eigen/Core>
#include <memory>
#include <string>
#include <vector>

#include "oris/importer/formats/blendshape_rig.h"
#include "oris/importer/formats/rig_description.h"

namespace oris::importer {

struct LipSyncOptions {
  // Half-width of the talking portion as a ratio of half the actor's corner-to-corner distance, measured
  // along the creature's corner-to-corner axis from its mouth centre on the creature neutral (> 0).
  double threshold = 1.0;
  double laplacian_weight = 1.0;   // w_L
  double talking_weight = 1000.0;  // omega_t: per constraint; large against w_L = 1 makes it near-hard
  double sealed_weight = 1000.0;   // omega_s
};

// End points of the talking portion for frames [frame, last_frame] (overrides the threshold there).
// s_start < 0.5 < s_end, contour parameters on the creature's inner-lip chains.
struct LipEndPoints {
  int frame = 0;
  int last_frame = 0;    // >= frame; the JSON's "last_frame", default = frame
  double s_start = 0.0;  // in [0, 0.5)
  double s_end = 1.0;    // in (0.5, 1]
};

// Reads the end-point overrides (`--lip-end-points`):
//   {"format": "oris.lip_end_points", "version": 1,
//    "frames": [{"frame": 12, "last_frame": 20, "s_start": 0.25, "s_end": 0.75}, ...]}
// ("last_frame" optional). Throws InputError naming `path` and the field (e.g. `frames[3].s_end`) on a
// missing or malformed file, a bad field, or overlapping frame ranges.
std::vector<LipEndPoints> read_lip_end_points(const std::string& path);

// Lip-sync quality of one frame or a clip, in rig units (multiply by unit_m * 1000 for mm).
//   opening(pose, s) = |g(s)| - |g_0(s)|: the upper-to-lower lip distance at s beyond the neutral's.
//   talking error at creature s = |opening_C(s) - opening_A(s')|, at the deformer's samples inside the
//   portion; sealed error = |g_C(s) - g_C0(s)| (how far the lips moved apart or across from their closed
//   rest) at those outside it.
struct LipSyncMetrics {
  std::vector<double> talking_errors;  // one per (frame, sample), rig units
  std::vector<double> sealed_errors;
  double talking_mean = 0.0, talking_p99 = 0.0, talking_max = 0.0;
  double sealed_mean = 0.0, sealed_p99 = 0.0, sealed_max = 0.0;
  void add(const LipSyncMetrics& other);  // appends the samples and recomputes the statistics
};

// A talking portion as the deformer uses it.
struct LipPortion {
  double s_start = 0.0, s_end = 1.0;
};

class LipSyncDeformer {
 public:
  // actor_neutral, creature_neutral  #V x 3, rig units (the same units), shared topology (`triangles`)
  // actor_description  the actor's rig description: lip contours, regions, fixed border (it holds for the
  //                    creature too: same vertex indices)
  // Throws InputError when the description has no usable lip contours, the sizes disagree, the options
  // are out of range, or an override lies outside [0, 1] / around the wrong side of the middle.
  LipSyncDeformer(const Vertices& actor_neutral, const Vertices& creature_neutral, const Triangles& triangles,
                  const RigDescription& actor_description, const LipSyncOptions& options,
                  std::vector<LipEndPoints> overrides = {});
  ~LipSyncDeformer();
  LipSyncDeformer(const LipSyncDeformer&) = delete;
  LipSyncDeformer& operator=(const LipSyncDeformer&) = delete;

  // The creature's extra dV (#V x 3, rig units) for one frame, added on top of creature_pose (the
  // transferred blendshapes + correctives); actor_pose is the actor's pose of the same frame (#V x 3).
  // Zero outside the mouth region. Thread-safe (const).
  Vertices deform(const Vertices& actor_pose, const Vertices& creature_pose, int frame) const;

  // The talking portion used on `frame` (the threshold's, or an override's).
  LipPortion portion(int frame) const;
  // The threshold's portion.
  LipPortion threshold_portion() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  friend LipSyncMetrics measure_lip_sync(const LipSyncDeformer&, const Vertices&, const Vertices&, int);
};

// Measures one frame: actor_pose and creature_pose (#V x 3, the creature's final pose, with or without
// the deformer's dV) against the portion `deformer` uses on `frame`.
LipSyncMetrics measure_lip_sync(const LipSyncDeformer& deformer, const Vertices& actor_pose,
                                const Vertices& creature_pose, int frame);

}  // namespace oris::importer
