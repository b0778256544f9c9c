// Step 2, the out-of-subspace corrective: the fast (Woodbury) solve reaches the same minimizer as a direct
// sparse LDLT and the paper's SparseQR; zero offsets when nothing asks for one; fixed vertices held; a
// single pull decays with distance; a pixel constraint's inverse_depth scales its energy by its square;
// solve() needs prepare()d vertices and gives bit-identical results from concurrent threads.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <queue>
#include <random>
#include <set>
#include <stdexcept>
#include <thread>

#include "oris/importer/core/input_error.h"
#include "oris/importer/rig/procedural_face.h"
#include "oris/importer/solve/corrective_solver.h"
#include "oris/importer/core/triangulate.h"
#include "oris/synth/helmet_cameras.h"

using namespace oris::importer;

namespace {

using oris::importer::PointConstraint;
using oris::importer::Vertices;

struct Scene {
  oris::importer::BlendshapeRig rig;
  oris::importer::RigDescription desc;
  std::vector<oris::importer::Camera> cameras;
  std::vector<int> hint;  // marker triangles and contour candidates
  std::unique_ptr<oris::importer::CorrectiveSolver> solver;
};

Scene& scene() {
  static Scene* s = [] {
    auto* sc = new Scene;
    sc->rig = oris::importer::make_procedural_face();
    sc->desc = oris::importer::annotate_procedural(sc->rig);
    sc->cameras = oris::synth::default_helmet_cameras(sc->rig, sc->desc);
    for (const auto& m : sc->desc.markers) sc->hint.insert(sc->hint.end(), m.vertices.begin(), m.vertices.end());
    for (const auto& [name, contour] : sc->desc.contours)
      for (const auto& candidate : contour.candidates) sc->hint.insert(sc->hint.end(), candidate.vertices.begin(), candidate.vertices.end());
    sc->solver = std::make_unique<oris::importer::CorrectiveSolver>(sc->rig.neutral, sc->rig.triangles, *sc->desc.corrective_vertices,
                                                          sc->desc.fixed_vertices, 1.0, sc->hint);
    return sc;
  }();
  return *s;
}

Eigen::Vector3d surface_point(const Vertices& v, const oris::importer::MarkerPoint& m) {
  Eigen::Vector3d x = Eigen::Vector3d::Zero();
  for (int k = 0; k < 3; ++k) x += m.weights[static_cast<size_t>(k)] * v.row(m.vertices[static_cast<size_t>(k)]).transpose();
  return x;
}

// Markers seen by both cameras (pixels off by up to `pixel_noise`), bundles on the first 60 markers (off
// by up to `point_noise` rig units), lip curve points (pixels) and lid points (3D) on candidate vertices.
std::vector<PointConstraint> constraints_on(const Scene& s, const Vertices& v, double pixel_noise, double point_noise,
                                                 unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> px(-pixel_noise, pixel_noise), pt(-point_noise, point_noise);
  const oris::importer::CorrectiveWeights w;
  std::vector<PointConstraint> out;
  const size_t markers = std::min<size_t>(100, s.desc.markers.size());
  for (size_t i = 0; i < markers; ++i) {
    const oris::importer::MarkerPoint& m = s.desc.markers[i];
    const Eigen::Vector3d x = surface_point(v, m);
    for (const oris::importer::Camera& cam : s.cameras)
      out.push_back(oris::importer::pixel_constraint(m.vertices, m.weights, oris::importer::project(cam.projection, x) + Eigen::Vector2d(px(rng), px(rng)),
                                           cam.projection, w.markers));
    if (i < 60)
      out.push_back(oris::importer::point_constraint(m.vertices, m.weights, x + Eigen::Vector3d(pt(rng), pt(rng), pt(rng)), w.bundles));
  }
  for (const auto& [name, contour] : s.desc.contours) {
    const std::vector<int>& chain = contour.candidates.front().vertices;
    const bool lid = !contour.eye.empty();
    for (size_t i = 0; i < chain.size(); i += 2) {
      const int vertex = chain[i];
      const Eigen::Vector3d x = v.row(vertex).transpose();
      if (lid) {
        out.push_back(oris::importer::point_constraint({vertex, 0, 0}, {1.0, 0, 0}, x + Eigen::Vector3d(pt(rng), pt(rng), pt(rng)), w.lids));
      } else {
        const oris::importer::Camera& cam = s.cameras[i % s.cameras.size()];
        out.push_back(oris::importer::pixel_constraint({vertex, 0, 0}, {1.0, 0, 0}, oris::importer::project(cam.projection, x) + Eigen::Vector2d(px(rng), px(rng)),
                                             cam.projection, w.curves));
      }
    }
  }
  return out;
}

Vertices blend_of(const Scene& s, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 0.6);
  Eigen::VectorXd weights(s.rig.shape_count());
  for (Eigen::Index i = 0; i < weights.size(); ++i) weights[i] = u(rng) * (i % 4 == 0);
  return s.rig.evaluate(weights);
}

double relative(const Vertices& a, const Vertices& b) { return (a - b).norm() / b.norm(); }

TEST(SolveCorrective, FastSolveMatchesDirectLdlt) {
  Scene& s = scene();
  const Vertices blend = blend_of(s, 1);
  const std::vector<PointConstraint> constraints = constraints_on(s, blend, 3.0, 0.1, 2);
  EXPECT_GT(constraints.size(), 300u);
  const Vertices fast = s.solver->solve(blend, constraints);
  const Vertices direct = s.solver->solve_direct(blend, constraints);
  ASSERT_GT(direct.norm(), 1e-3);
  EXPECT_LT(relative(fast, direct), 1e-6);
}

TEST(SolveCorrective, FastSolveMatchesDirectLdltAndSparseQrOnTheMouth) {
  // SparseQR of the whole face takes minutes (the paper's "seconds per frame" on its smaller mesh): the
  // QR comparison runs with the mouth region as the corrective, its border with the rest of the face fixed.
  Scene& s = scene();
  const std::vector<int>& mouth = s.desc.regions.at("mouth");
  std::vector<char> inside(static_cast<size_t>(s.rig.vertex_count()), 0);
  for (int v : mouth) inside[static_cast<size_t>(v)] = 1;
  std::set<int> border;
  for (Eigen::Index t = 0; t < s.rig.triangles.rows(); ++t)
    for (int k = 0; k < 3; ++k) {
      const int a = s.rig.triangles(t, k), b = s.rig.triangles(t, (k + 1) % 3);
      if (inside[static_cast<size_t>(a)] && !inside[static_cast<size_t>(b)]) border.insert(a);
    }
  ASSERT_FALSE(border.empty());
  oris::importer::CorrectiveSolver solver(s.rig.neutral, s.rig.triangles, mouth, {border.begin(), border.end()}, 1.0, s.hint);
  const Vertices blend = blend_of(s, 11);
  const std::vector<PointConstraint> constraints = constraints_on(s, blend, 3.0, 0.1, 12);
  const Vertices fast = solver.solve(blend, constraints);
  const Vertices direct = solver.solve_direct(blend, constraints);
  const Vertices qr = solver.solve_qr(blend, constraints);
  ASSERT_GT(qr.norm(), 1e-3);
  EXPECT_LT(relative(fast, direct), 1e-6);
  EXPECT_LT(relative(fast, qr), 1e-6);
  EXPECT_LT(relative(direct, qr), 1e-6);
}

TEST(SolveCorrective, FastSolveMatchesDirectOnVerticesOutsideTheHint) {
  // Constraints on random triangles the constructor did not precompute: prepare() grows the cache.
  Scene& s = scene();
  const Vertices blend = blend_of(s, 5);
  std::mt19937 rng(9);
  std::uniform_int_distribution<Eigen::Index> tri(0, s.rig.triangles.rows() - 1);
  std::vector<PointConstraint> constraints;
  for (int i = 0; i < 40; ++i) {
    const Eigen::Index t = tri(rng);
    const std::array<int, 3> v{s.rig.triangles(t, 0), s.rig.triangles(t, 1), s.rig.triangles(t, 2)};
    const std::array<double, 3> w{0.2, 0.3, 0.5};
    Eigen::Vector3d x = Eigen::Vector3d::Zero();
    for (int k = 0; k < 3; ++k) x += w[static_cast<size_t>(k)] * blend.row(v[static_cast<size_t>(k)]).transpose();
    constraints.push_back(oris::importer::point_constraint(v, w, x + Eigen::Vector3d(0.05, -0.02, 0.03), 1.0));
  }
  std::vector<int> touched;
  for (const PointConstraint& c : constraints) touched.insert(touched.end(), c.vertices.begin(), c.vertices.end());
  const int before = s.solver->cached_count();
  s.solver->prepare(touched);
  EXPECT_GE(s.solver->cached_count(), before);
  const Vertices fast = s.solver->solve(blend, constraints);
  const Vertices direct = s.solver->solve_direct(blend, constraints);
  ASSERT_GT(direct.norm(), 1e-4);
  EXPECT_LT(relative(fast, direct), 1e-6);
}

TEST(SolveCorrective, NoConstraintsGiveZero) {
  Scene& s = scene();
  const Vertices blend = blend_of(s, 3);
  EXPECT_EQ(s.solver->solve(blend, {}).cwiseAbs().maxCoeff(), 0.0);
  EXPECT_EQ(s.solver->solve_direct(blend, {}).cwiseAbs().maxCoeff(), 0.0);
}

TEST(SolveCorrective, ConstraintsAlreadySatisfiedGiveZero) {
  Scene& s = scene();
  const Vertices blend = blend_of(s, 4);
  const std::vector<PointConstraint> constraints = constraints_on(s, blend, 0.0, 0.0, 5);
  EXPECT_LT(s.solver->solve(blend, constraints).cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_LT(s.solver->solve_direct(blend, constraints).cwiseAbs().maxCoeff(), 1e-9);
}

TEST(SolveCorrective, FixedAndNonCorrectiveVerticesStayExactlyZero) {
  Scene& s = scene();
  const Vertices blend = blend_of(s, 6);
  const Vertices dv = s.solver->solve(blend, constraints_on(s, blend, 5.0, 0.2, 7));
  ASSERT_GT(dv.norm(), 1e-3);
  for (int v : s.desc.fixed_vertices) EXPECT_EQ(dv.row(v).cwiseAbs().maxCoeff(), 0.0) << "fixed vertex " << v;
  std::vector<char> corrective(static_cast<size_t>(s.rig.vertex_count()), 0);
  for (int v : *s.desc.corrective_vertices) corrective[static_cast<size_t>(v)] = 1;
  int outside = 0;
  for (int v = 0; v < s.rig.vertex_count(); ++v)
    if (!corrective[static_cast<size_t>(v)]) {
      ++outside;
      ASSERT_EQ(dv.row(v).cwiseAbs().maxCoeff(), 0.0) << "vertex " << v;
    }
  EXPECT_GT(outside, 0);
}

TEST(SolveCorrective, SinglePullMovesItsVertexAndDecaysAlongAPathAway) {
  Scene& s = scene();
  const Vertices& blend = s.rig.neutral;
  const std::vector<int>& lip = s.desc.contours.at("lip_upper").candidates.front().vertices;
  const int pulled = lip[lip.size() / 2];
  const Eigen::Vector3d offset(0.0, 0.0, 0.3);  // rig units (3 mm)
  const Vertices dv = s.solver->solve(
      blend, {oris::importer::point_constraint({pulled, 0, 0}, {1.0, 0, 0}, blend.row(pulled).transpose() + offset, 1.0)});
  const Eigen::Vector3d moved = dv.row(pulled).transpose();
  EXPECT_GT(moved.dot(offset), 0.0);
  EXPECT_LT((moved - offset).norm(), offset.norm());
  // Breadth-first path from the pulled vertex to the nearest fixed vertex, through corrective vertices.
  std::vector<std::set<int>> adjacent(static_cast<size_t>(s.rig.vertex_count()));
  for (Eigen::Index t = 0; t < s.rig.triangles.rows(); ++t)
    for (int k = 0; k < 3; ++k) {
      const int a = s.rig.triangles(t, k), b = s.rig.triangles(t, (k + 1) % 3);
      adjacent[static_cast<size_t>(a)].insert(b);
      adjacent[static_cast<size_t>(b)].insert(a);
    }
  std::vector<char> fixed(static_cast<size_t>(s.rig.vertex_count()), 0);
  for (int v : s.desc.fixed_vertices) fixed[static_cast<size_t>(v)] = 1;
  std::vector<int> parent(static_cast<size_t>(s.rig.vertex_count()), -2);
  std::queue<int> frontier;
  frontier.push(pulled);
  parent[static_cast<size_t>(pulled)] = -1;
  int reached = -1;
  while (!frontier.empty() && reached < 0) {
    const int v = frontier.front();
    frontier.pop();
    for (int w : adjacent[static_cast<size_t>(v)])
      if (parent[static_cast<size_t>(w)] == -2) {
        parent[static_cast<size_t>(w)] = v;
        if (fixed[static_cast<size_t>(w)]) reached = w;
        frontier.push(w);
      }
  }
  ASSERT_GE(reached, 0);
  std::vector<double> magnitude;  // from the fixed vertex back to the pulled one
  for (int v = reached; v >= 0; v = parent[static_cast<size_t>(v)]) magnitude.push_back(dv.row(v).norm());
  ASSERT_GT(magnitude.size(), 5u);
  EXPECT_EQ(magnitude.front(), 0.0);
  for (size_t i = 1; i < magnitude.size(); ++i) EXPECT_GE(magnitude[i], magnitude[i - 1]) << "step " << i;
}

TEST(SolveCorrective, PieceWithoutFixedVertexIsDampedAndStillExact) {
  // Two separate triangles: the first has a fixed vertex, the second floats (damped).
  Vertices v(6, 3);
  v << 0, 0, 0, 1, 0, 0, 0, 1, 0, 5, 0, 0, 6, 0, 0, 5, 1, 0;
  oris::importer::Triangles f(2, 3);
  f << 0, 1, 2, 3, 4, 5;
  oris::importer::CorrectiveSolver solver(v, f, {}, {0}, 1.0, {1, 2, 4});
  const std::vector<PointConstraint> c = {
      oris::importer::point_constraint({1, 2, 0}, {0.5, 0.5, 0}, Eigen::Vector3d(0.5, 0.5, 0.4), 1.0),
      oris::importer::point_constraint({4, 0, 0}, {1.0, 0, 0}, Eigen::Vector3d(6, 0, 1), 1.0)};
  const Vertices fast = solver.solve(v, c), direct = solver.solve_direct(v, c), qr = solver.solve_qr(v, c);
  EXPECT_TRUE(fast.allFinite());
  EXPECT_LT(relative(fast, direct), 1e-6);
  EXPECT_LT(relative(fast, qr), 1e-6);
  EXPECT_EQ(fast.row(0).norm(), 0.0);
  EXPECT_GT(fast(4, 2), 0.5);  // the floating triangle follows its pull
}

TEST(SolveCorrective, InverseDepthScalesAPixelConstraintsEnergyByItsSquare) {
  // omega |d r|^2 = (omega d^2) |r|^2: the same minimizer. A 3D constraint ignores inverse_depth.
  Scene& s = scene();
  const Vertices blend = blend_of(s, 21);
  const oris::importer::MarkerPoint& m = s.desc.markers.front();
  const oris::importer::Projection& P = s.cameras.front().projection;
  const Eigen::Vector2d pixel = oris::importer::project(P, surface_point(blend, m)) + Eigen::Vector2d(4.0, -3.0);
  PointConstraint scaled = oris::importer::pixel_constraint(m.vertices, m.weights, pixel, P, 0.5);
  scaled.inverse_depth = 0.1;
  const PointConstraint folded = oris::importer::pixel_constraint(m.vertices, m.weights, pixel, P, 0.5 * 0.1 * 0.1);
  PointConstraint bundle = oris::importer::point_constraint(m.vertices, m.weights, surface_point(blend, m) + Eigen::Vector3d(0.1, 0, 0), 0.5);
  PointConstraint bundle_with_depth = bundle;
  bundle_with_depth.inverse_depth = 7.0;
  const Vertices a = s.solver->solve(blend, {scaled, bundle_with_depth});
  const Vertices b = s.solver->solve(blend, {folded, bundle});
  const Vertices b_direct = s.solver->solve_direct(blend, {folded, bundle});
  ASSERT_GT(b.norm(), 1e-4);
  EXPECT_LT(relative(a, b), 1e-9);
  EXPECT_LT(relative(a, b_direct), 1e-6);
  // And the depth matters: alone, the pixel row with energy weight 0.5 pulls further than with 0.5 x 0.01.
  const Vertices unscaled = s.solver->solve(blend, {oris::importer::pixel_constraint(m.vertices, m.weights, pixel, P, 0.5)});
  EXPECT_GT(unscaled.norm(), (1.0 + 1e-6) * s.solver->solve(blend, {scaled}).norm());
}

TEST(SolveCorrective, SolveNeedsPreparedVertices) {
  // A strip of two triangles, vertex 0 fixed, nothing cached at construction.
  Vertices v(4, 3);
  v << 0, 0, 0, 1, 0, 0, 0, 1, 0, 1, 1, 0;
  oris::importer::Triangles f(2, 3);
  f << 0, 1, 2, 1, 3, 2;
  oris::importer::CorrectiveSolver solver(v, f, {}, {0}, 1.0);
  EXPECT_EQ(solver.cached_count(), 0);
  const std::vector<PointConstraint> c = {oris::importer::point_constraint({3, 0, 0}, {1.0, 0, 0}, Eigen::Vector3d(1, 1, 0.5), 1.0)};
  try {
    (void)solver.solve(v, c);
    ADD_FAILURE() << "expected std::logic_error";
  } catch (const std::logic_error& e) {
    EXPECT_NE(std::string(e.what()).find("prepare"), std::string::npos) << e.what();
  }
  solver.prepare({0, 0});  // fixed: ignored
  EXPECT_EQ(solver.cached_count(), 0);
  EXPECT_THROW((void)solver.solve(v, c), std::logic_error);
  solver.prepare({3, 3});
  EXPECT_EQ(solver.cached_count(), 1);
  const Vertices fast = solver.solve(v, c);
  ASSERT_GT(fast.norm(), 1e-3);
  EXPECT_LT(relative(fast, solver.solve_direct(v, c)), 1e-6);
  EXPECT_THROW(solver.prepare({4}), oris::importer::InputError);
}

TEST(SolveCorrective, ConcurrentSolvesMatchSequentialBitForBit) {
  Scene& s = scene();
  const oris::importer::CorrectiveSolver& solver = *s.solver;
  constexpr int kFrames = 4;
  std::vector<Vertices> blends;
  std::vector<std::vector<PointConstraint>> constraints;
  std::vector<Vertices> sequential;
  for (int i = 0; i < kFrames; ++i) {
    blends.push_back(blend_of(s, 40 + static_cast<unsigned>(i)));
    constraints.push_back(constraints_on(s, blends.back(), 3.0, 0.1, 50 + static_cast<unsigned>(i)));
    sequential.push_back(solver.solve(blends.back(), constraints.back()));
  }
  // Two threads, each solving its half of the frames a few times over, overlapping in time.
  std::vector<Vertices> concurrent(kFrames);
  auto worker = [&](int first) {
    for (int repeat = 0; repeat < 3; ++repeat)
      for (int i = first; i < kFrames; i += 2) concurrent[static_cast<size_t>(i)] = solver.solve(blends[static_cast<size_t>(i)], constraints[static_cast<size_t>(i)]);
  };
  std::thread a(worker, 0), b(worker, 1);
  a.join();
  b.join();
  for (int i = 0; i < kFrames; ++i) {
    ASSERT_GT(sequential[static_cast<size_t>(i)].norm(), 1e-3);
    EXPECT_EQ((concurrent[static_cast<size_t>(i)] - sequential[static_cast<size_t>(i)]).cwiseAbs().maxCoeff(), 0.0) << "frame " << i;
  }
}

TEST(SolveCorrective, EverythingFixedGivesZero) {
  Vertices v(3, 3);
  v << 0, 0, 0, 1, 0, 0, 0, 1, 0;
  oris::importer::Triangles f(1, 3);
  f << 0, 1, 2;
  oris::importer::CorrectiveSolver solver(v, f, {0, 1, 2}, {0, 1, 2});
  EXPECT_EQ(solver.free_count(), 0);
  const std::vector<PointConstraint> c = {
      oris::importer::point_constraint({0, 1, 2}, {0.3, 0.3, 0.4}, Eigen::Vector3d(1, 1, 1), 1.0)};
  EXPECT_EQ(solver.solve(v, c).cwiseAbs().maxCoeff(), 0.0);
  EXPECT_EQ(solver.solve_qr(v, c).cwiseAbs().maxCoeff(), 0.0);
}

TEST(SolveCorrective, BadInputThrows) {
  Vertices v(3, 3);
  v << 0, 0, 0, 1, 0, 0, 0, 1, 0;
  oris::importer::Triangles f(1, 3);
  f << 0, 1, 2;
  EXPECT_THROW(oris::importer::CorrectiveSolver(v, f, {0, 1, 5}, {0}), oris::importer::InputError);
  EXPECT_THROW(oris::importer::CorrectiveSolver(v, f, {}, {0}, -1.0), oris::importer::InputError);
  oris::importer::CorrectiveSolver solver(v, f, {}, {0}, 1.0, {0, 1, 2});
  EXPECT_THROW(oris::importer::CorrectiveSolver(v, f, {}, {0}, 1.0, {3}), oris::importer::InputError);
  EXPECT_THROW(solver.solve(v, {oris::importer::point_constraint({9, 0, 0}, {1, 0, 0}, Eigen::Vector3d::Zero(), 1.0)}),
               oris::importer::InputError);
  EXPECT_THROW(solver.solve(v, {oris::importer::point_constraint({1, 0, 0}, {1, 0, 0}, Eigen::Vector3d::Zero(), -2.0)}),
               oris::importer::InputError);
  PointConstraint bad_depth = oris::importer::pixel_constraint({1, 0, 0}, {1, 0, 0}, Eigen::Vector2d::Zero(), oris::importer::Projection::Identity(), 1.0);
  bad_depth.inverse_depth = std::nan("");
  EXPECT_THROW(solver.solve(v, {bad_depth}), oris::importer::InputError);
  EXPECT_THROW(solver.solve(Vertices::Zero(2, 3), {}), oris::importer::InputError);
  // A slot with weight 0 is unused: its index is not checked.
  EXPECT_NO_THROW(solver.solve(v, {oris::importer::point_constraint({1, 99, -5}, {1, 0, 0}, Eigen::Vector3d(1, 0, 1), 1.0)}));
}

}  // namespace
