// `oris eval --rig R.rig.json --truth T.pc2 --solved S.pc2 [--out METRICS.json] [--plot ERR.png]`:
// vertex error per region (face, mouth, eyes, ...) in mm: mean, p99, max, worst vertex and frame,
// overall and per frame.
#include <cstdio>
#include <string>
#include <nlohmann/json.hpp>

#include "arg_parser.h"
#include "command_files.h"
#include "commands.h"
#include "error_plot.h"
#include "oris/importer/core/atomic_file.h"
#include "oris/importer/core/input_error.h"
#include "oris/importer/formats/point_cache_io.h"
#include "oris/importer/formats/rig_description_io.h"
#include "oris/importer/solve/vertex_error.h"

using namespace oris::importer;

namespace oris::cli {

namespace {

nlohmann::ordered_json stats_json(const ErrorStats& s) {
  return {{"mean_mm", s.mean_mm}, {"p99_mm", s.p99_mm}, {"max_mm", s.max_mm}};
}

}  // namespace

int run_eval(int argc, char** argv) {
  if (argc >= 2 && std::string(argv[1]) == "calibration") return run_eval_calibration(argc - 1, argv + 1);
  ArgParser args("oris eval", "Vertex error of a solved performance against ground truth, per region, in mm.");
  args.option("rig", "R.rig.json", "the rig description (its regions)", true);
  args.option("truth", "T.pc2", "the true meshes", true);
  args.option("solved", "S.pc2", "the solved meshes", true);
  args.option("out", "METRICS.json", "write the metrics as JSON");
  args.option("plot", "ERR.png", "plot the error per frame by region");
  if (!args.parse(argc, argv)) return 0;
  CommandFiles files("oris eval");
  for (const char* flag : {"rig", "truth", "solved"}) files.input(std::string("--") + flag, args.get(flag));
  for (const char* flag : {"out", "plot"})
    if (args.has(flag)) files.output(std::string("--") + flag, args.get(flag));
  files.check();

  const RigDescription desc = read_rig_description(args.get("rig"));
  if (desc.regions.empty()) throw InputError(args.get("rig"), "regions", "expected at least one region to measure");
  for (const auto& [name, vertices] : desc.regions)  // an empty region would report 0 mm, not "unmeasured"
    if (vertices.empty())
      throw InputError(args.get("rig"), "regions." + name, "expected at least one vertex to measure the region over");
  const PointCache truth = read_point_cache(args.get("truth"));
  const PointCache solved = read_point_cache(args.get("solved"));
  const VertexErrorReport report =
      measure_vertex_error(truth, solved, desc.regions, args.get("truth"), args.get("solved"));

  std::printf("%-10s %8s %10s %10s %10s %12s %10s\n", "region", "vertices", "mean mm", "p99 mm", "max mm",
              "worst vertex", "at frame");
  for (const RegionError& r : report.regions)
    std::printf("%-10s %8d %10.4f %10.4f %10.4f %12d %10d\n", r.region.c_str(), r.vertex_count, r.overall.mean_mm,
                r.overall.p99_mm, r.overall.max_mm, r.worst_vertex, r.worst_frame);

  if (args.has("out")) {
    nlohmann::ordered_json j;
    j["format"] = "oris.metrics";
    j["version"] = 1;
    j["truth"] = args.get("truth");
    j["solved"] = args.get("solved");
    j["frame_count"] = report.frames.size();
    for (const RegionError& r : report.regions) {
      nlohmann::ordered_json region = stats_json(r.overall);
      region["vertex_count"] = r.vertex_count;
      region["worst_vertex"] = r.worst_vertex;
      region["worst_frame"] = r.worst_frame;
      j["regions"][r.region] = region;
    }
    nlohmann::ordered_json frames = nlohmann::ordered_json::array();
    for (size_t f = 0; f < report.frames.size(); ++f) {
      nlohmann::ordered_json frame;
      frame["frame"] = report.frames[f];
      for (const RegionError& r : report.regions) frame[r.region] = stats_json(r.frames[f]);
      frames.push_back(frame);
    }
    j["frames"] = frames;
    write_file_atomically(args.get("out"), j.dump(1) + "\n");
  }
  if (args.has("plot")) write_error_plot(report, args.get("plot"));
  files.commit();
  return 0;
}

}  // namespace oris::cli
