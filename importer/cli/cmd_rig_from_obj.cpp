// `oris rig from-obj DIR --neutral FILE.obj --out RIG.glb [--unit-m U] [--shapes A,B,...|@LIST.txt]
// [--mesh-name NAME] [--quiet]`: an OBJ-per-shape rig (every OBJ in the neutral's vertex order) to a
// glTF rig whose morph targets are shape - neutral.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "arg_parser.h"
#include "command_files.h"
#include "commands.h"
#include "oris/importer/core/atomic_file.h"
#include "oris/importer/core/input_error.h"
#include "oris/importer/core/progress.h"
#include "oris/importer/formats/rig_gltf_io.h"
#include "oris/importer/formats/rig_obj_io.h"

using namespace oris::importer;

namespace oris::cli {

namespace fs = std::filesystem;

namespace {

std::string trim(const std::string& s) {
  const size_t a = s.find_first_not_of(" \t\r\n");
  if (a == std::string::npos) return "";
  return s.substr(a, s.find_last_not_of(" \t\r\n") - a + 1);
}

// Shape names from "A,B,C" or from "@LIST.txt" (one name per line or comma-separated; # comments).
std::vector<std::string> parse_shape_list(const std::string& value) {
  std::string text = value;
  if (!value.empty() && value[0] == '@') {
    text = read_file(value.substr(1));
    std::string without_comments;
    size_t start = 0;
    while (start <= text.size()) {
      size_t end = text.find('\n', start);
      if (end == std::string::npos) end = text.size();
      std::string line = text.substr(start, end - start);
      line = line.substr(0, line.find('#'));
      without_comments += line + ",";
      start = end + 1;
    }
    text = without_comments;
  }
  std::vector<std::string> names;
  size_t start = 0;
  while (start <= text.size()) {
    size_t end = text.find(',', start);
    if (end == std::string::npos) end = text.size();
    std::string name = trim(text.substr(start, end - start));
    if (name.size() > 4 && name.compare(name.size() - 4, 4, ".obj") == 0) name.resize(name.size() - 4);
    if (!name.empty()) names.push_back(name);
    start = end + 1;
  }
  return names;
}

// DIR/FILE when FILE is relative and DIR has it; else FILE as given.
fs::path resolve_in(const fs::path& dir, const fs::path& file) {
  if (file.is_absolute()) return file;
  std::error_code ec;
  if (fs::exists(dir / file, ec)) return dir / file;
  return file;
}

bool same_file(const fs::path& a, const fs::path& b) {
  std::error_code ec;
  return fs::equivalent(a, b, ec);
}

}  // namespace

int run_rig_from_obj(int argc, char** argv) {
  ArgParser args("oris rig from-obj",
                 "Builds a glTF rig from one OBJ per blendshape (all in the neutral's vertex order): morph target "
                 "deltas are shape - neutral, named by the OBJ file names.");
  args.positional("DIR", "the folder of shape OBJs");
  args.option("neutral", "FILE.obj", "the neutral mesh: DIR/FILE.obj, or FILE.obj as given when DIR has none", true);
  args.option("out", "RIG.glb", "the glTF rig to write", true);
  args.option("unit-m", "U", "metres per OBJ unit (ICT-FaceKit: 0.01)", false, "1");
  args.option("shapes", "A,B,...|@LIST.txt",
              "the shapes, in order (default: every *.obj in DIR but the neutral, sorted by name)");
  args.option("mesh-name", "NAME", "the glTF mesh name", false, "face");
  args.flag("quiet", "no progress bar");
  if (!args.parse(argc, argv)) return 0;

  const auto start = std::chrono::steady_clock::now();
  const fs::path dir = args.get("DIR");
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) throw InputError(dir.string(), "", "a folder of OBJ files");
  const double unit_m = args.get_double("unit-m");
  if (!(unit_m > 0)) throw UsageError("oris rig from-obj: --unit-m must be positive, got " + args.get("unit-m"));
  const fs::path neutral = resolve_in(dir, args.get("neutral"));
  if (!fs::is_regular_file(neutral, ec)) throw InputError(neutral.string(), "", "the neutral OBJ (it does not exist)");
  const fs::path out = args.get("out");
  CommandFiles files("oris rig from-obj");
  files.input("--neutral", neutral.string());

  std::vector<std::string> shape_files;
  if (args.has("shapes") && !args.get("shapes").empty()) {
    for (const std::string& name : parse_shape_list(args.get("shapes"))) {
      const fs::path file = dir / (name + ".obj");
      if (!fs::is_regular_file(file, ec))
        throw InputError(file.string(), "", "the OBJ of shape '" + name + "' given by --shapes (it does not exist)");
      shape_files.push_back(file.string());
    }
    if (shape_files.empty()) throw UsageError("oris rig from-obj: --shapes names no shape");
  } else {
    for (const fs::directory_entry& e : fs::directory_iterator(dir)) {
      if (!e.is_regular_file() || e.path().extension() != ".obj" || same_file(e.path(), neutral)) continue;
      shape_files.push_back(e.path().string());
    }
    std::sort(shape_files.begin(), shape_files.end());
  }

  for (const std::string& file : shape_files) files.input("the shape OBJ", file);
  files.output_creating_folder("--out", out.string());
  files.check();

  BlendshapeRig rig;
  {
    Progress progress("reading OBJs", static_cast<long>(shape_files.size() + 1), args.has("quiet"));
    rig = load_obj_rig(neutral.string(), shape_files, unit_m, [&](size_t, size_t) { progress.advance(); });
  }
  save_rig_glb(rig, out.string(), args.get("mesh-name"));
  files.commit();
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::printf("%s: %d vertices, %ld triangles, %d shapes, %ju bytes, %.2f s\n", out.string().c_str(),
              rig.vertex_count(), static_cast<long>(rig.triangles.rows()), rig.shape_count(),
              static_cast<uintmax_t>(fs::file_size(out, ec)), seconds);
  return 0;
}

}  // namespace oris::cli
