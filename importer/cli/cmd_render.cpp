// `oris render CLIP.glb --frame N --out IMG.png [--node actor|creature] [--camera VIEW|FILE.cameras.json:NAME]
// [--size WxH] [--overrides O.json] [--no-correctives] [--wireframe]`: one frame of a performance clip
// rendered headless (OSMesa) through the runtime's GPU path: the clip loaded by oris_runtime_gltf, the
// frame's weights, overrides and corrective from runtime::GpuMorphFrame, positions and normals by the
// reference GLSL 3.3 shaders (transform feedback; docs/render.md), drawn lit like `oris rig preview`.
//
// N is a capture frame number in the clip's range (clip start_frame .. last frame). --camera names a
// view of the node's neutral (oris/render/clip_views.h: front, left, right, three-quarter, mouth) or a
// camera of an `oris.cameras` file; that file's projections are in rig units, --camera-unit-m (metres
// per rig unit, default 0.01 as the procedural rig and ICT-FaceKit) converts them to the clip's metres,
// and --size, when given, rescales its image. The PNG is written atomically.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <string>
#include <tuple>
#include <vector>

#include "arg_parser.h"
#include "command_files.h"
#include "commands.h"
#include "overrides_warning.h"
#include "oris/gltf/gltf_mesh.h"
#include "oris/importer/formats/capture_io.h"
#include "oris/importer/core/input_error.h"
#include "oris/importer/formats/overrides_io.h"
#include "oris/loader/load_clip.h"
#include "oris/render/clip_views.h"
#include "oris/render/gpu_morph_renderer.h"
#include "oris/render/offscreen_context.h"
#include "oris/render/png.h"
#include "oris/runtime/gpu_morph_frame.h"

using namespace oris::importer;

namespace oris::cli {

namespace {

// "WxH" with each side in [16, 8192].
std::pair<int, int> parse_render_size(const std::string& text) {
  int w = 0, h = 0;
  char x = 0, extra = 0;
  if (std::sscanf(text.c_str(), "%d%c%d%c", &w, &x, &h, &extra) != 3 || (x != 'x' && x != 'X') || w < 16 || h < 16 ||
      w > 8192 || h > 8192)
    throw UsageError("oris render: --size expects WxH with sides in 16..8192, got '" + text + "'");
  return {w, h};
}

// A whole number, or UsageError naming the flag.
long parse_integer(const std::string& text, const char* flag) {
  char* end = nullptr;
  const long v = std::strtol(text.c_str(), &end, 10);
  if (text.empty() || *end != '\0') throw UsageError(std::string("oris render: ") + flag + " expects a whole number, got '" + text + "'");
  return v;
}

std::shared_ptr<const runtime::Clip> load_clip_for_render(const std::string& path) {
  try {
    return loader::load_clip(path);
  } catch (const gltf::GltfError& e) {
    throw InputError(e.file(), e.field(), e.expected());
  }
}

// The camera `name` of an oris.cameras file, converted from rig units to metres and to width x height
// (when given: the image scaled, the principal point with it). Near and far bracket the node's mesh.
render::PinholeCamera file_camera(const std::string& file, const std::string& name, double unit_m,
                                  const runtime::ClipNode& node, int width, int height) {
  const std::vector<Camera> cameras = read_cameras(file);
  const Camera* camera = nullptr;
  std::string names;
  for (const Camera& c : cameras) {
    if (c.name == name) camera = &c;
    names += (names.empty() ? "" : ", ") + c.name;
  }
  if (!camera) throw InputError(file, "cameras", "a camera named '" + name + "' (the file has " + names + ")");
  render::PinholeCamera out;
  out.width = width > 0 ? width : camera->width;
  out.height = height > 0 ? height : camera->height;
  Eigen::Matrix<double, 3, 3> scale = Eigen::Matrix<double, 3, 3>::Identity();
  scale(0, 0) = double(out.width) / camera->width;
  scale(1, 1) = double(out.height) / camera->height;
  Eigen::Matrix4d metres_to_rig = Eigen::Matrix4d::Identity();
  metres_to_rig.block<3, 3>(0, 0) *= 1.0 / unit_m;
  out.projection = scale * camera->projection * metres_to_rig;
  double nearest = INFINITY, farthest = 0;
  const std::vector<float>& p = node.positions();
  for (size_t v = 0; v < node.vertex_count(); ++v) {
    const double d = render::camera_depth(out.projection, Eigen::Vector3d(p[v * 3], p[v * 3 + 1], p[v * 3 + 2]));
    nearest = std::min(nearest, d);
    farthest = std::max(farthest, d);
  }
  if (!(nearest > 0))
    throw InputError(file, "cameras." + name + ".projection",
                     "a camera with the whole mesh in front of it (check --camera-unit-m: the mesh is in metres)");
  out.near_depth = 0.5 * nearest;
  out.far_depth = 2.0 * farthest;
  return out;
}

}  // namespace

int run_render(int argc, char** argv) {
  ArgParser args("oris render",
                 "One frame of a performance clip, rendered headless (OSMesa) through the runtime's GPU path "
                 "(GLSL 3.3 morph and normal shaders, transform feedback): the weights after the overrides, "
                 "the exact corrective, lit.");
  args.positional("clip", "CLIP.glb, written by `oris solve` or `oris merge`");
  args.option("frame", "N", "the capture frame to render (in the clip's frame range)", true);
  args.option("out", "IMG.png", "the picture to write", true);
  args.option("node", "actor|creature", "the clip's node to render", false, "actor");
  args.option("camera", "VIEW|FILE.cameras.json:NAME",
              "front|left|right|three-quarter|mouth (framing the node's neutral), or a camera of an oris.cameras file",
              false, "front");
  args.option("camera-unit-m", "U", "metres per rig unit of a cameras file's projections", false, "0.01");
  args.option("size", "WxH", "picture size in pixels (default 512x512, or the file camera's size)");
  args.option("overrides", "O.json", "animator weight overrides (oris.overrides, spec/formats.md)");
  args.flag("no-correctives", "the blendshapes only, without the corrective");
  args.flag("wireframe", "draw the mesh's edges");
  args.flag("quiet", "no summary");
  if (!args.parse(argc, argv)) return 0;

  const std::string path = args.get("clip"), out = args.get("out"), node_name = args.get("node"),
                    camera_name = args.get("camera");
  const long frame = parse_integer(args.get("frame"), "--frame");
  int width = 0, height = 0;
  if (args.has("size")) std::tie(width, height) = parse_render_size(args.get("size"));
  const size_t colon = camera_name.rfind(':');
  const bool from_file = colon != std::string::npos;
  const std::vector<std::string>& views = render::clip_view_names();
  if (!from_file && std::find(views.begin(), views.end(), camera_name) == views.end())
    throw UsageError("oris render: --camera expects front, left, right, three-quarter, mouth or FILE.cameras.json:NAME, "
                     "got '" + camera_name + "'");
  char* end = nullptr;
  const std::string unit_text = args.get("camera-unit-m");
  const double unit_m = std::strtod(unit_text.c_str(), &end);
  if (unit_text.empty() || *end != '\0' || !(unit_m > 0) || !std::isfinite(unit_m))
    throw UsageError("oris render: --camera-unit-m expects a positive number, got '" + unit_text + "'");

  CommandFiles files("oris render");
  files.input("CLIP.glb", path);
  if (args.has("overrides")) files.input("--overrides", args.get("overrides"));
  if (from_file) files.input("--camera", camera_name.substr(0, colon));
  files.output("--out", out);
  files.check();

  const std::shared_ptr<const runtime::Clip> clip = load_clip_for_render(path);
  if (frame < clip->start_frame() || frame > clip->last_frame())
    throw UsageError("oris render: --frame " + std::to_string(frame) + " is outside the clip's frames " +
                     std::to_string(clip->start_frame()) + ".." + std::to_string(clip->last_frame()) + " (" + path + ")");
  const int node_index = clip->find_node(node_name);
  if (node_index < 0) {
    std::string names;
    for (const std::string& n : clip->node_names()) names += (names.empty() ? "" : ", ") + n;
    throw InputError(path, "--node " + node_name, "a node of the clip (it has " + names + ")");
  }
  const runtime::ClipNode& node = clip->node(size_t(node_index));

  runtime::GpuMorphFrame morph_frame(clip, size_t(node_index));
  morph_frame.set_correctives_enabled(!args.has("no-correctives"));
  if (args.has("overrides")) {
    const std::string overrides_path = args.get("overrides");
    const Overrides overrides = read_overrides(overrides_path);
    warn_overrides_outside_clip(overrides, clip->start_frame(), clip->last_frame(), overrides_path, path);
    std::string error;
    if (!morph_frame.set_overrides(overrides, &error))
      throw InputError(overrides_path, "", "overrides that apply to " + path + " (" + error + ")");
  }
  const double time_s = (double(frame) - clip->time_origin_frame()) / clip->fps();
  if (!morph_frame.evaluate(time_s))
    throw InputError(path, "frame " + std::to_string(frame), "a frame the runtime can evaluate");

  const render::PinholeCamera camera =
      from_file ? file_camera(camera_name.substr(0, colon), camera_name.substr(colon + 1), unit_m, node, width, height)
                : render::clip_view_camera(node, camera_name, width > 0 ? width : 512, height > 0 ? height : 512);

  render::OffscreenContext gl(camera.width, camera.height);
  render::GpuMorphRenderer gpu(gl, node);
  const auto start = std::chrono::steady_clock::now();
  gpu.morph(morph_frame);
  render::ShadedStyle style;
  style.wireframe = args.has("wireframe");
  style.wireframe_width_px = 0.6f;
  style.background = {34, 38, 46, 255};
  const render::RgbaImage image = gpu.draw(camera, style);
  const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  render::write_png(image, out);
  files.commit();

  if (!args.has("quiet"))
    std::printf("%s: %dx%d, node %s, frame %ld, camera %s, %zu of %zu targets active, %s, GPU morph + draw %.1f ms\n",
                out.c_str(), image.width, image.height, node.name().c_str(), frame, camera_name.c_str(),
                morph_frame.active_targets().size(), node.target_count(),
                !morph_frame.corrective().empty()  ? "exact corrective"
                : args.has("no-correctives")       ? "no correctives (--no-correctives)"
                : node.correctives().present()     ? "no correctives (corrective_amount 0)"
                                                   : "no correctives (the clip has none)",
                ms);
  return 0;
}

}  // namespace oris::cli
