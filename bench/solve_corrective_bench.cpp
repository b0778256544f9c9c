// Step 2, the out-of-subspace corrective (corrective_solver.h), one frame on the procedural face:
// 100 markers x 2 cameras (eq. 1) + 60 bundles (eq. 2) + lip curve points (eq. 1) and lid points (eq. 2).
//   BM_Solve_Corrective_Setup/procedural:  per shot: Laplacian, LDLT of N, N^-1 on the constrained vertices.
//   BM_Solve_Corrective/procedural:        per frame, the fast (Woodbury) path.
//   BM_Solve_Corrective_Direct/procedural: per frame, sparse LDLT of the whole 3#free normal matrix.
//   BM_Solve_Corrective/mouth, BM_Solve_Corrective_QR/mouth: the fast path and the paper's SparseQR on the
//     mouth region alone (SparseQR of the whole face takes minutes per frame).
//   BM_Solve_Corrective_Setup/ict, BM_Solve_Corrective/ict: the same frame on ICT-FaceKit, with
//     ORIS_ICT_RIG=<build>/data/ict/ict.rig.json (made by `ctest -R data.ict`), skipped without it.
#include <benchmark/benchmark.h>

#include <cstdlib>
#include <memory>
#include <random>
#include <set>
#include <utility>

#include "oris/importer/rig/procedural_face.h"
#include "oris/importer/formats/load_rig.h"
#include "oris/importer/formats/rig_description_io.h"
#include "oris/importer/solve/corrective_solver.h"
#include "oris/importer/core/triangulate.h"
#include "oris/synth/helmet_cameras.h"

using namespace oris::importer;

namespace {

using oris::importer::PointConstraint;
using oris::importer::Vertices;

struct Frame {
  oris::importer::BlendshapeRig rig;
  oris::importer::RigDescription desc;
  std::vector<int> hint;
  std::vector<int> mouth, mouth_border;
  Vertices blend;
  std::vector<PointConstraint> constraints;
  int curve_points = 0;
};

// The frame's constraints on `rig` seen by the default helmet cameras.
Frame* make_frame(oris::importer::BlendshapeRig rig, oris::importer::RigDescription desc) {
  auto* s = new Frame;
  s->rig = std::move(rig);
  s->desc = std::move(desc);
  if (!s->desc.corrective_vertices) {
    s->desc.corrective_vertices.emplace(static_cast<size_t>(s->rig.vertex_count()));
    for (int v = 0; v < s->rig.vertex_count(); ++v) (*s->desc.corrective_vertices)[static_cast<size_t>(v)] = v;
  }
  const std::vector<oris::importer::Camera> cameras = oris::synth::default_helmet_cameras(s->rig, s->desc);
  for (const auto& m : s->desc.markers) s->hint.insert(s->hint.end(), m.vertices.begin(), m.vertices.end());
  for (const auto& [name, contour] : s->desc.contours)
    for (const auto& c : contour.candidates) s->hint.insert(s->hint.end(), c.vertices.begin(), c.vertices.end());
  if (s->desc.regions.count("mouth")) s->mouth = s->desc.regions.at("mouth");
  std::vector<char> inside(static_cast<size_t>(s->rig.vertex_count()), 0);
  for (int v : s->mouth) inside[static_cast<size_t>(v)] = 1;
  std::set<int> border;
  for (Eigen::Index t = 0; t < s->rig.triangles.rows(); ++t)
    for (int k = 0; k < 3; ++k) {
      const int a = s->rig.triangles(t, k), b = s->rig.triangles(t, (k + 1) % 3);
      if (inside[static_cast<size_t>(a)] && !inside[static_cast<size_t>(b)]) border.insert(a);
    }
  s->mouth_border.assign(border.begin(), border.end());

  std::mt19937 rng(1);
  std::uniform_real_distribution<double> u(0.0, 0.6), px(-3.0, 3.0), pt(-0.1, 0.1);
  Eigen::VectorXd weights(s->rig.shape_count());
  for (Eigen::Index i = 0; i < weights.size(); ++i) weights[i] = u(rng) * (i % 4 == 0);
  s->blend = s->rig.evaluate(weights);
  const oris::importer::CorrectiveWeights w;
  for (size_t i = 0; i < std::min<size_t>(100, s->desc.markers.size()); ++i) {
    const oris::importer::MarkerPoint& m = s->desc.markers[i];
    Eigen::Vector3d x = Eigen::Vector3d::Zero();
    for (int k = 0; k < 3; ++k) x += m.weights[static_cast<size_t>(k)] * s->blend.row(m.vertices[static_cast<size_t>(k)]).transpose();
    for (const oris::importer::Camera& cam : cameras)
      s->constraints.push_back(oris::importer::pixel_constraint(m.vertices, m.weights, oris::importer::project(cam.projection, x) + Eigen::Vector2d(px(rng), px(rng)),
                                                      cam.projection, w.markers));
    if (i < 60)
      s->constraints.push_back(oris::importer::point_constraint(m.vertices, m.weights, x + Eigen::Vector3d(pt(rng), pt(rng), pt(rng)), w.bundles));
  }
  for (const auto& [name, contour] : s->desc.contours) {
    const std::vector<int>& chain = contour.candidates.front().vertices;
    for (size_t i = 0; i < chain.size(); i += 2) {
      const Eigen::Vector3d x = s->blend.row(chain[i]).transpose();
      ++s->curve_points;
      if (!contour.eye.empty()) {
        s->constraints.push_back(oris::importer::point_constraint({chain[i], 0, 0}, {1.0, 0, 0}, x + Eigen::Vector3d(pt(rng), pt(rng), pt(rng)), w.lids));
      } else {
        const oris::importer::Camera& cam = cameras[i % cameras.size()];
        s->constraints.push_back(oris::importer::pixel_constraint({chain[i], 0, 0}, {1.0, 0, 0}, oris::importer::project(cam.projection, x) + Eigen::Vector2d(px(rng), px(rng)),
                                                        cam.projection, w.curves));
      }
    }
  }
  return s;
}

const Frame& frame() {
  static const Frame* f = [] {
    oris::importer::BlendshapeRig rig = oris::importer::make_procedural_face();
    oris::importer::RigDescription desc = oris::importer::annotate_procedural(rig);
    return make_frame(std::move(rig), std::move(desc));
  }();
  return *f;
}

// ICT-FaceKit's frame, nullptr without ORIS_ICT_RIG.
const Frame* ict_frame() {
  static const Frame* f = []() -> const Frame* {
    const char* path = std::getenv("ORIS_ICT_RIG");
    if (!path) return nullptr;
    oris::importer::LoadedRig loaded = oris::importer::load_rig(path);
    return make_frame(std::move(loaded.rig), std::move(loaded.description));
  }();
  return f;
}

std::unique_ptr<oris::importer::CorrectiveSolver> face_solver(const Frame& f) {
  return std::make_unique<oris::importer::CorrectiveSolver>(f.rig.neutral, f.rig.triangles, *f.desc.corrective_vertices,
                                                  f.desc.fixed_vertices, 1.0, f.hint);
}

void counters(benchmark::State& state, const Frame& f, const oris::importer::CorrectiveSolver& solver) {
  state.counters["free_vertices"] = solver.free_count();
  state.counters["cached_vertices"] = solver.cached_count();
  state.counters["constraints"] = static_cast<double>(f.constraints.size());
  state.counters["curve_points"] = f.curve_points;
}

void BM_Solve_Corrective_Setup(benchmark::State& state) {
  const Frame& f = frame();
  std::unique_ptr<oris::importer::CorrectiveSolver> solver;
  for (auto _ : state) solver = face_solver(f);
  counters(state, f, *solver);
}
BENCHMARK(BM_Solve_Corrective_Setup)->Name("BM_Solve_Corrective_Setup/procedural")->Unit(benchmark::kMillisecond)->Iterations(3);

void BM_Solve_Corrective(benchmark::State& state) {
  const Frame& f = frame();
  auto solver = face_solver(f);
  for (auto _ : state) benchmark::DoNotOptimize(solver->solve(f.blend, f.constraints).data());
  counters(state, f, *solver);
}
BENCHMARK(BM_Solve_Corrective)->Name("BM_Solve_Corrective/procedural")->Unit(benchmark::kMillisecond);

void BM_Solve_Corrective_Direct(benchmark::State& state) {
  const Frame& f = frame();
  auto solver = face_solver(f);
  for (auto _ : state) benchmark::DoNotOptimize(solver->solve_direct(f.blend, f.constraints).data());
  counters(state, f, *solver);
}
BENCHMARK(BM_Solve_Corrective_Direct)->Name("BM_Solve_Corrective_Direct/procedural")->Unit(benchmark::kMillisecond)->Iterations(3);

std::unique_ptr<oris::importer::CorrectiveSolver> mouth_solver(const Frame& f) {
  return std::make_unique<oris::importer::CorrectiveSolver>(f.rig.neutral, f.rig.triangles, f.mouth, f.mouth_border, 1.0, f.hint);
}

void BM_Solve_Corrective_Mouth(benchmark::State& state) {
  const Frame& f = frame();
  auto solver = mouth_solver(f);
  for (auto _ : state) benchmark::DoNotOptimize(solver->solve(f.blend, f.constraints).data());
  counters(state, f, *solver);
}
BENCHMARK(BM_Solve_Corrective_Mouth)->Name("BM_Solve_Corrective/mouth")->Unit(benchmark::kMillisecond);

void BM_Solve_Corrective_QR(benchmark::State& state) {
  const Frame& f = frame();
  auto solver = mouth_solver(f);
  for (auto _ : state) benchmark::DoNotOptimize(solver->solve_qr(f.blend, f.constraints).data());
  counters(state, f, *solver);
}
BENCHMARK(BM_Solve_Corrective_QR)->Name("BM_Solve_Corrective_QR/mouth")->Unit(benchmark::kMillisecond)->Iterations(1);

void BM_Solve_Corrective_Setup_Ict(benchmark::State& state) {
  const Frame* f = ict_frame();
  if (!f) {
    state.SkipWithError("set ORIS_ICT_RIG to an ict.rig.json (ctest -R data.ict makes build/<dir>/data/ict/)");
    return;
  }
  std::unique_ptr<oris::importer::CorrectiveSolver> solver;
  for (auto _ : state) solver = face_solver(*f);
  counters(state, *f, *solver);
}
BENCHMARK(BM_Solve_Corrective_Setup_Ict)->Name("BM_Solve_Corrective_Setup/ict")->Unit(benchmark::kMillisecond)->Iterations(1);

void BM_Solve_Corrective_Ict(benchmark::State& state) {
  const Frame* f = ict_frame();
  if (!f) {
    state.SkipWithError("set ORIS_ICT_RIG to an ict.rig.json (ctest -R data.ict makes build/<dir>/data/ict/)");
    return;
  }
  auto solver = face_solver(*f);
  for (auto _ : state) benchmark::DoNotOptimize(solver->solve(f->blend, f->constraints).data());
  counters(state, *f, *solver);
}
BENCHMARK(BM_Solve_Corrective_Ict)->Name("BM_Solve_Corrective/ict")->Unit(benchmark::kMillisecond);

}  // namespace
