// oris_farm_compare: how far a farm's merged shot is from a whole-shot run (tests/farm/slurm_ict_facecap.sh).
//
//   oris_farm_compare --clips WHOLE.glb MERGED.glb [--pc2 WHOLE.pc2 MERGED.pc2] [--weights-csv WHOLE.csv MERGED.csv]
//                     [--weights-tolerance 1e-6] [--mesh-tolerance-m 1e-6]
//
// --clips: the two clips must hold the same frames, fps, targets and corrective vertices; then the largest
// weight difference over every frame and target, and the largest distance (metres) between the meshes
// each clip gives at each frame: neutral + sum_k w_k target_k + the exact corrective (decoded whatever the
// codec), in double. --pc2: the largest vertex distance (metres) over every sample, same start frame and
// sizes. --weights-csv: the same header and frame column, then the largest weight difference.
// Prints one line per comparison; exit 0 when every difference is within its tolerance, 1 when one is
// larger or the files disagree in layout, 2 on bad usage.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <exception>
#include <fstream>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "oris/gltf/clip.h"
#include "oris/importer/formats/point_cache_io.h"

using namespace oris::importer;

namespace {

[[noreturn]] void fail(const std::string& message) { throw std::runtime_error(message); }

// The mesh clip `c` gives at sample i: #V x 3, metres.
std::vector<double> clip_mesh(const oris::gltf::Clip& c, const oris::gltf::ClipCorrectiveDecoder* decoder, int i) {
  const size_t v = c.mesh.vertex_count(), t = c.mesh.target_count();
  std::vector<double> mesh(c.mesh.positions.begin(), c.mesh.positions.end());
  const float* w = c.weights.data() + static_cast<size_t>(i) * t;
  for (size_t k = 0; k < t; ++k) {
    if (w[k] == 0.0f) continue;
    const std::vector<float>& d = c.mesh.target_deltas[k];
    for (size_t j = 0; j < 3 * v; ++j) mesh[j] += double{w[k]} * d[j];
  }
  if (decoder) {
    const std::vector<float> delta = decoder->decode(i);
    const std::vector<uint32_t>& vertices = c.correctives->vertices;
    for (size_t j = 0; j < vertices.size(); ++j)
      for (size_t a = 0; a < 3; ++a) mesh[3 * size_t{vertices[j]} + a] += delta[3 * j + a];
  }
  return mesh;
}

double max_distance(const double* a, const double* b, size_t vertices) {
  double worst = 0;
  for (size_t j = 0; j < vertices; ++j)
    worst = std::max(worst, std::hypot(a[3 * j] - b[3 * j], a[3 * j + 1] - b[3 * j + 1], a[3 * j + 2] - b[3 * j + 2]));
  return worst;
}

// Returns {max weight difference, max mesh distance in metres}.
std::pair<double, double> compare_clips(const std::string& pa, const std::string& pb) {
  const oris::gltf::Clip a = oris::gltf::read_clip(pa), b = oris::gltf::read_clip(pb);
  const std::string both = pa + " and " + pb;
  if (a.start_frame != b.start_frame || a.frame_count != b.frame_count)
    fail(both + ": frames differ (" + std::to_string(a.start_frame) + "+" + std::to_string(a.frame_count) + " vs " +
         std::to_string(b.start_frame) + "+" + std::to_string(b.frame_count) + ")");
  if (a.fps != b.fps || a.time_origin_frame != b.time_origin_frame) fail(both + ": fps or time origin differ");
  if (a.mesh.target_names != b.mesh.target_names) fail(both + ": morph targets differ");
  if (a.mesh.positions != b.mesh.positions || a.mesh.target_deltas != b.mesh.target_deltas)
    fail(both + ": the rig meshes differ");
  if (a.weights.size() != b.weights.size()) fail(both + ": weight counts differ");
  if (a.correctives.has_value() != b.correctives.has_value() ||
      (a.correctives && a.correctives->vertices != b.correctives->vertices))
    fail(both + ": corrective vertex sets differ");
  double weights = 0, mesh = 0;
  for (size_t i = 0; i < a.weights.size(); ++i)
    weights = std::max(weights, std::abs(double{a.weights[i]} - double{b.weights[i]}));
  std::unique_ptr<oris::gltf::ClipCorrectiveDecoder> da, db;
  if (a.correctives) {
    da = std::make_unique<oris::gltf::ClipCorrectiveDecoder>(a);
    db = std::make_unique<oris::gltf::ClipCorrectiveDecoder>(b);
  }
  for (int i = 0; i < a.frame_count; ++i) {
    const std::vector<double> ma = clip_mesh(a, da.get(), i), mb = clip_mesh(b, db.get(), i);
    mesh = std::max(mesh, max_distance(ma.data(), mb.data(), a.mesh.vertex_count()));
  }
  return {weights, mesh};
}

double compare_pc2(const std::string& pa, const std::string& pb) {
  const oris::importer::PointCache a = oris::importer::read_point_cache(pa), b = oris::importer::read_point_cache(pb);
  if (a.point_count != b.point_count || a.sample_count != b.sample_count || a.start_frame != b.start_frame)
    fail(pa + " and " + pb + ": points, samples or start frame differ");
  double worst = 0;
  const std::vector<double> da(a.positions.begin(), a.positions.end()), db(b.positions.begin(), b.positions.end());
  for (int s = 0; s < a.sample_count; ++s) {
    const size_t at = static_cast<size_t>(s) * a.point_count * 3;
    worst = std::max(worst, max_distance(da.data() + at, db.data() + at, static_cast<size_t>(a.point_count)));
  }
  return worst;
}

std::vector<std::string> csv_lines(const std::string& path) {
  std::ifstream in(path);
  if (!in) fail(path + ": cannot open");
  std::vector<std::string> lines;
  for (std::string line; std::getline(in, line);)
    if (!line.empty()) lines.push_back(line);
  if (lines.empty()) fail(path + ": empty");
  return lines;
}

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> out;
  std::stringstream s(line);
  for (std::string cell; std::getline(s, cell, ',');) out.push_back(cell);
  return out;
}

double compare_csv(const std::string& pa, const std::string& pb) {
  const std::vector<std::string> a = csv_lines(pa), b = csv_lines(pb);
  if (a.size() != b.size()) fail(pa + " and " + pb + ": row counts differ");
  if (a[0] != b[0]) fail(pa + " and " + pb + ": headers differ");
  double worst = 0;
  for (size_t r = 1; r < a.size(); ++r) {
    const std::vector<std::string> ca = split(a[r]), cb = split(b[r]);
    if (ca.size() != cb.size() || ca.empty() || ca[0] != cb[0])
      fail(pa + " and " + pb + ": row " + std::to_string(r) + " has other cells or another frame");
    for (size_t c = 1; c < ca.size(); ++c) worst = std::max(worst, std::abs(std::stod(ca[c]) - std::stod(cb[c])));
  }
  return worst;
}

bool report(const char* what, double value, double tolerance, const char* unit) {
  const bool ok = value <= tolerance;
  std::printf("%-26s max difference %.3g %s (tolerance %.3g): %s\n", what, value, unit, tolerance, ok ? "ok" : "TOO LARGE");
  return ok;
}

}  // namespace

int main(int argc, char** argv) {
  std::string clips[2], pc2[2], csv[2];
  double weights_tolerance = 1e-6, mesh_tolerance_m = 1e-6;
  try {
    for (int i = 1; i < argc; ++i) {
      const std::string flag = argv[i];
      auto pair = [&](std::string* out) {
        if (i + 2 >= argc) throw std::invalid_argument(flag + " needs two files");
        out[0] = argv[++i];
        out[1] = argv[++i];
      };
      auto number = [&]() {
        if (i + 1 >= argc) throw std::invalid_argument(flag + " needs a number");
        return std::stod(argv[++i]);
      };
      if (flag == "--clips") pair(clips);
      else if (flag == "--pc2") pair(pc2);
      else if (flag == "--weights-csv") pair(csv);
      else if (flag == "--weights-tolerance") weights_tolerance = number();
      else if (flag == "--mesh-tolerance-m") mesh_tolerance_m = number();
      else throw std::invalid_argument("unknown option " + flag);
    }
    if (clips[0].empty() && pc2[0].empty() && csv[0].empty()) throw std::invalid_argument("nothing to compare");
  } catch (const std::exception& e) {
    std::fprintf(stderr, "oris_farm_compare: %s\nusage: oris_farm_compare --clips A.glb B.glb [--pc2 A.pc2 B.pc2] "
                         "[--weights-csv A.csv B.csv] [--weights-tolerance 1e-6] [--mesh-tolerance-m 1e-6]\n",
                 e.what());
    return 2;
  }
  try {
    bool ok = true;
    if (!clips[0].empty()) {
      const auto [weights, mesh] = compare_clips(clips[0], clips[1]);
      ok &= report("clip weights", weights, weights_tolerance, "");
      ok &= report("clip meshes", mesh, mesh_tolerance_m, "m");
    }
    if (!pc2[0].empty()) ok &= report("pc2 meshes", compare_pc2(pc2[0], pc2[1]), mesh_tolerance_m, "m");
    if (!csv[0].empty()) ok &= report("weights csv", compare_csv(csv[0], csv[1]), weights_tolerance, "");
    return ok ? 0 : 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "oris_farm_compare: %s\n", e.what());
    return 1;
  }
}
