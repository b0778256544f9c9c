// The lip-sync deformer (paper section 5.1, issue 7 item 3): when the creature's mouth is much wider than
// the actor's, the transferred shapes open the creature's whole (wide) lip line the way the actor opens
// his, so the opening is spread over the wrong stretch and the lips do not read. The deformer picks the
// *talking portion* of the creature's inner-lip contours, maps the actor's lip corners to its end points
// (arc-length correspondence in between, as in section 4.2), and solves the out-of-subspace Laplacian
// problem of section 4.3 (CorrectiveSolver, solve_corrective.h) for an extra dV on top of the creature's
// pose:
//
//   min_dV  w_L ||L dV||^2 + sum_talking omega_t |g_C(s) - t(s)|^2 + sum_sealed omega_s |g_C(s) - g_C0(s)|^2
//
//   t(s) = m(s) (|g_C0(s)| + |g_A(s')| - |g_A0(s')|)^+ / |m(s)|,   m(s) = g_C0(s) + g_A(s') - g_A0(s')
//
// (the creature's rest gap moved as the actor's moved, rescaled so the creature's lip distance grows by
// exactly the actor's: |g_C| - |g_C0| = |g_A| - |g_A0| even where the two rest gaps differ)
// with g(s) = U(s) - L(s) the upper-to-lower lip difference (3-vector, rig units) at contour parameter s
// on a pose (U, L: the points at s on the inner-lip upper / lower chains), C the creature pose + dV, A the
// actor pose, C0 / A0 the neutrals (the lips at rest are closed: the opening is the change from rest, so
// the rest pose asks for no change); s' the actor parameter corresponding to creature parameter s. The
// samples s are the creature's upper and lower chain vertices (each against the other chain's point at
// its s), the corners the chains share left out (their gap is zero by construction).
// Each term is one PointConstraint (3D, eq. 2) whose skin point combines an upper vertex with weight +1 and
// the two lower vertices bracketing s with weights -(1 - t), -t (or a lower vertex with -1 and two upper
// ones): linear in dV, so the solve stays the exact least-squares one, factored once per creature.
// L is the cotangent Laplacian of the creature neutral on its "mouth" region (the description's regions,
// else its corrective vertices, else all); the region's border and the description's fixed vertices are
// held at dV = 0.
//
// The inner lip line: the lip_upper / lip_lower candidate pair find_mouth_corners() picks (creature_sculpt.h),
// the same vertex chains on actor and creature (shared topology). s is chain_parameter() of each chain on
// its own neutral (0 at the -x corner, 0.5 at the middle vertex, 1 at the +x corner; arc length per half).
//
// The talking portion, [s_start, s_end] on the creature (both chains): the part of the creature's upper inner-lip
// chain around the middle whose distance from the creature's mouth centre along the corner-to-corner axis
// stays within threshold x (half the actor's corner-to-corner distance) on the creature neutral:
//   |(U_C0(s) - centre_C0) . axis_C0| <= threshold * actor_corner_distance / 2
// so threshold is a ratio, 1 (the default) gives a talking portion about as wide as the actor's mouth, and a
// threshold at or above the creature / actor mouth ratio gives the whole lip line (the deformer then only
// re-imposes the actor's opening point for point). Per-frame overrides (LipEndPoints) replace the end points.
// The correspondence: s in [s_start, 0.5] maps linearly to s' in [0, 0.5] and [0.5, s_end] to [0.5, 1] (s is
// arc length per half, so this is arc-length correspondence with corner to end point and middle to middle).
// The sealed stretch: s in [0, s_start) and (s_end, 1], constrained to the creature neutral's difference
// (the lips at rest are closed), i.e. zero opening.
#pragma once

#include <Eigen/Core>
#include <memory>
#include <string>
#include <vector>

#include "oris/importer/blendshape_rig.h"
#include "oris/importer/rig_description.h"

namespace oris {

struct LipSyncOptions {
  // Half-width of the talking portion as a ratio of half the actor's corner-to-corner distance, measured
  // along the creature's corner-to-corner axis from its mouth centre on the creature neutral (> 0).
  double threshold = 1.0;
  double laplacian_weight = 1.0;   // w_L
  double talking_weight = 1000.0;  // omega_t: per constraint; large against w_L = 1 makes it near-hard
  double sealed_weight = 1000.0;   // omega_s
};

// End points of the talking portion for frames [frame, last_frame] (overrides the threshold there).
// s_start < 0.5 < s_end, contour parameters on the creature's inner-lip chains (see above).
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

}  // namespace oris
