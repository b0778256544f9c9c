// Contour-to-curve correspondence (paper 4.2): per camera and frame, each traced curve is matched to the
// rig's candidate edge-contour with the most silhouette edges on the mesh it is chosen on; the chain is cut
// to the curve's span and projected, its end points go to the closest curve points and its interior by
// normalized arc length: 2D point constraints (eq. 1). Units: rig units, pixels. Pure functions (safe to
// call concurrently). Errors: InputError naming `file` (an unknown camera, a curve of fewer than 2
// points), std::invalid_argument for a projection_mesh of another size.
//   ContourSetup setup = make_contour_setup(rig.neutral, rig.triangles, desc);   // once per shot
//   ContourCorrespondence c = contour_correspondence(setup, capture.cameras, frame, V_prev, previous);
#pragma once

#include <Eigen/Core>
#include <array>
#include <map>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "oris/importer/formats/blendshape_rig.h"
#include "oris/importer/formats/capture.h"
#include "oris/importer/formats/rig_description.h"
#include "oris/importer/solve/point_constraints.h"
#include "oris/importer/solve/silhouette.h"

namespace oris::importer {

// One vertex pulled towards a pixel through one camera (eq. 1).
struct ContourPointConstraint {
  int vertex = -1;                                 // rig vertex index
  int camera = -1;                                 // index into the capture's cameras
  Eigen::Vector2d pixel = Eigen::Vector2d::Zero();  // target, pixels
  double weight = 0.5;                             // omega: the contour weight
  std::string contour;                             // kContourNames entry (lids: "lid_...")
};

// The candidate used for each (contour name, camera index).
using ContourChoices = std::map<std::pair<std::string, int>, int>;

// A candidate with what the correspondence needs precomputed.
struct CandidateParameter {
  std::vector<int> vertices;  // the chain, s = 0 .. 1
  std::vector<double> s;      // #vertices: the contour parameter of each vertex (chain_parameter)
};

// What stays the same over a shot: the topology and every candidate's s.
struct ContourSetup {
  SilhouetteTopology topology;
  std::map<std::string, std::vector<CandidateParameter>> contours;  // per contour name, per candidate
  std::map<std::string, std::string> eye;                            // per contour name: "L", "R" or ""
};

// s of each vertex of `candidate` on the neutral (formats.md): with a middle, 0 .. 0.5 by arc length
// from the first vertex to the middle and 0.5 .. 1 from the middle to the last; without, arc length
// over the whole chain. A zero-length part is spread evenly by vertex count.
//   neutral  #V x 3, rig units
std::vector<double> chain_parameter(const Vertices& neutral, const ContourCandidate& candidate);

// Indices into the chain of the vertices whose s lies in span (within 1e-9), as [first, last]. Spans
// that hold fewer than 2 vertices get the two vertices bracketing them.
std::array<int, 2> sub_chain_range(std::span<const double> s, std::array<double, 2> span);

ContourSetup make_contour_setup(const Vertices& neutral, const Triangles& F, const RigDescription& desc);

// The candidate of `contour` with the most silhouette edges on the part of its chain inside `span`,
// seen from C on mesh V; ties go to `previous` (when it is one of the tied), then to the lowest index.
// `silhouette_edges`, when given, receives the winner's count.
int choose_candidate(const ContourSetup& setup, const std::string& contour, const Vertices& V, const Eigen::Vector3d& C,
                     std::array<double, 2> span, int previous = -1, int* silhouette_edges = nullptr);

// End-point + arc-length correspondence in any dimension (2D pixels, 3D rig units): the first and
// last rows of `chain` (#M x D, M >= 1, the sub-chain's points in order) go to the points of the
// polyline `curve` (#N x D, N >= 2) closest to them; row i in between goes to the curve point at the
// same fraction of arc length between those two, the fraction being row i's arc length along `chain`
// over the chain's (i / (M - 1) when the chain has zero length). Returns #M x D targets.
Eigen::MatrixXd arc_length_correspondence(const Eigen::MatrixXd& chain, const Eigen::MatrixXd& curve);

// The closest point to `p` on the polyline `curve` (#N x D) as its arc length from curve's first row.
double closest_arc_length(const Eigen::MatrixXd& curve, const Eigen::VectorXd& p);

// The point of the polyline `curve` at arc length t from its first row (clamped to the curve).
Eigen::VectorXd point_at_arc_length(const Eigen::MatrixXd& curve, double t);

struct ContourOptions {
  double weight = 0.5;                // omega of every constraint (the paper's contour weight)
  const ContourChoices* fixed = nullptr;  // --fixed-contours: use these choices where they hold a valid index
  bool lids = true;                   // also the lid curves (2D, step 1 uses them); false: lips only
  bool trim_to_curve = true;          // cut the sub-chain to the vertices projecting nearest the curve's ends
  // The mesh the chosen chain is projected on for the arc-length correspondence (#V x 3 rig units);
  // null: V, the mesh the candidate is chosen on. The solver chooses on the previous frame's mesh (the
  // paper) and projects on this frame's marker fit, so a frame hardly depends on the frames before it.
  const Vertices* projection_mesh = nullptr;
};

struct ContourChoiceReport {
  std::string contour;
  int camera = -1;
  int candidate = -1;
  int silhouette_edges = 0;  // the chosen candidate's count on the curve's span
  bool fixed = false;        // taken from ContourOptions::fixed
};

struct ContourCorrespondence {
  std::vector<ContourPointConstraint> points;  // curve by curve, along each sub-chain
  ContourChoices choices;                      // per (contour, camera) the candidate used
  std::vector<ContourChoiceReport> report;     // one per curve used, in the frame's order
};

// The 2D contour constraints of `frame`: for each traced curve whose contour the rig describes (others
// are skipped), the chosen candidate's sub-chain for the curve's span projected through its camera
// on V and matched to the curve. Throws InputError naming `file` when a curve's camera is not in
// `cameras` or it has fewer than 2 points.
//   V  #V x 3, the mesh the choice and the projection use (the previous frame's solve), rig units
//   previous  the previous frame's choices, for ties
ContourCorrespondence contour_correspondence(const ContourSetup& setup, const std::vector<Camera>& cameras,
                                             const CaptureFrame& frame, const Vertices& V,
                                             const ContourChoices& previous, const ContourOptions& options = {},
                                             const std::string& file = "capture");

// The constraints as the solver's point constraints (point_constraints.h): pixel constraints on
// single vertices (barycentric weights 1, 0, 0) through their camera's projection, omega = weight.
std::vector<PointConstraint> as_point_constraints(const std::vector<ContourPointConstraint>& points,
                                                  const std::vector<Camera>& cameras);

}  // namespace oris::importer
