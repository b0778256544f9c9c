// read_clip: a performance clip (layout in clip.h) read through the checked glTF document of
// gltf_document.h: extras.oris_clip, the node and its mesh, the "performance" weights animation, the
// portable corrective targets (split off the rig's) and the ORIS_corrective_deltas extension (raw
// deltas or a pca_residual stream, fully validated), for one node or every animated node, every
// reference, count and byte range checked before use.
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <set>

#include "clip_layout.h"
#include "gltf_document.h"
#include "oris/corrective_stream.h"
#include "oris/gltf/clip.h"

namespace oris::gltf {

namespace {

using namespace internal;

constexpr size_t kUnbounded = std::numeric_limits<size_t>::max() / 64;  // dense_only: the file's bytes bound it

const AccessorUse kTimesUse{1, {kFloat}, "animation times need FLOAT", kUnbounded, true};
const AccessorUse kWeightsUse{1, {kFloat}, "clip weights need FLOAT", kUnbounded, true};
const AccessorUse kVerticesUse{
    1, {kUnsignedByte, kUnsignedShort, kUnsignedInt}, "corrective vertices need unsigned integers", kUnbounded, true};
const AccessorUse kDeltasUse{3, {kFloat}, "corrective deltas need FLOAT", kUnbounded, true};

// An integer member of `object` within int's range.
int int_member(const Document& doc, const json& object, const char* key, const std::string& path) {
  const json* v = Document::member(object, key);
  if (!v) doc.fail(path + "." + key, "a required integer (missing)");
  if (!v->is_number_integer() || v->get<int64_t>() < std::numeric_limits<int>::min() ||
      v->get<int64_t>() > std::numeric_limits<int>::max())
    doc.fail(path + "." + key, "an integer frame number, found " + v->dump());
  return static_cast<int>(v->get<int64_t>());
}

// extras.oris_clip into `clip` (fps, frames, provenance).
void read_clip_extras(const Document& doc, Clip& clip) {
  const std::string path = "extras.oris_clip";
  const json* extras = Document::member(doc.root(), "extras");
  const json* info = extras ? Document::member(*extras, "oris_clip") : nullptr;
  if (!info || !info->is_object()) doc.fail(path, "an object (is this an oris clip?)");
  const json* version = Document::member(*info, "version");
  if (!version || !version->is_number_integer() || version->get<int64_t>() != 1)
    doc.fail(path + ".version", "1, found " + (version ? version->dump() : std::string("nothing")));
  const json* fps = Document::member(*info, "fps");
  if (!fps || !fps->is_number() || !std::isfinite(fps->get<double>()) || fps->get<double>() <= 0)
    doc.fail(path + ".fps", "a positive number of samples per second, found " + (fps ? fps->dump() : "nothing"));
  clip.fps = fps->get<double>();
  clip.time_origin_frame = int_member(doc, *info, "time_origin_frame", path);
  clip.start_frame = int_member(doc, *info, "start_frame", path);
  clip.frame_count = int_member(doc, *info, "frame_count", path);
  if (clip.frame_count < 1) doc.fail(path + ".frame_count", "at least 1, found " + std::to_string(clip.frame_count));
  if (int64_t{clip.start_frame} + clip.frame_count - 1 > std::numeric_limits<int>::max())
    doc.fail(path + ".frame_count", "a last frame that fits in an int");
  if (const json* unit = Document::member(*info, "unit_m"); unit && !(unit->is_number() && unit->get<double>() == 1.0))
    doc.fail(path + ".unit_m", "1 (clips are in metres), found " + unit->dump());
  if (const json* provenance = Document::member(*info, "provenance")) {
    if (!provenance->is_object()) doc.fail(path + ".provenance", "a JSON object");
    clip.provenance_json = provenance->dump();
  }
}

// The animation named "performance": its index.
size_t find_performance(const Document& doc) {
  const json& animations = doc.array("animations");
  for (size_t i = 0; i < animations.size(); ++i)
    if (const json* name = Document::member(animations[i], "name"); name && *name == "performance") return i;
  doc.fail("animations", "an animation named \"performance\" (the file has " + std::to_string(animations.size()) +
                             " animations)");
}

// The channel of `animation` driving the weights of `node`, if any.
std::optional<size_t> weights_channel(const Document& doc, size_t animation, size_t node) {
  const std::string apath = "animations[" + std::to_string(animation) + "]";
  const json* channels = Document::member(doc.array("animations")[animation], "channels");
  if (!channels || !channels->is_array()) doc.fail(apath + ".channels", "an array");
  for (size_t c = 0; c < channels->size(); ++c) {
    const json* target = Document::member((*channels)[c], "target");
    if (!target || !target->is_object()) doc.fail(apath + ".channels[" + std::to_string(c) + "].target", "an object");
    const json* n = Document::member(*target, "node");
    const json* p = Document::member(*target, "path");
    if (n && n->is_number_unsigned() && n->get<size_t>() == node && p && *p == "weights") return c;
  }
  return std::nullopt;
}

// The node the clip is about: by name; else the one carrying the corrective extension; else the first
// node with a mesh whose weights "performance" drives.
size_t select_node(const Document& doc, size_t animation, const std::string& node_name) {
  const json& nodes = doc.array("nodes");
  if (!node_name.empty()) {
    std::string names;
    for (size_t i = 0; i < nodes.size(); ++i) {
      const json* name = Document::member(nodes[i], "name");
      if (name && *name == node_name) return i;
      if (name && name->is_string()) names += (names.empty() ? "" : ", ") + name->get<std::string>();
    }
    doc.fail("nodes", "a node named '" + node_name + "'; the file has " + (names.empty() ? "none named" : names));
  }
  for (size_t i = 0; i < nodes.size(); ++i) {
    const json* extensions = Document::member(nodes[i], "extensions");
    if (extensions && Document::member(*extensions, kCorrectiveExtension)) return i;
  }
  for (size_t i = 0; i < nodes.size(); ++i)
    if (Document::member(nodes[i], "mesh") && weights_channel(doc, animation, i)) return i;
  doc.fail("nodes", "a node with a mesh whose weights the animation \"performance\" drives");
}

// accessors[index].count checked against `expected` before anything is decoded.
void expect_count(const Document& doc, size_t index, const std::string& field, size_t expected, const char* what) {
  const std::string apath = "accessors[" + std::to_string(index) + "]";
  const json& a = doc.array("accessors").at(index);
  if (!a.is_object()) doc.fail(field, "accessor " + std::to_string(index) + " is not an object");
  const size_t count = doc.unsigned_member(a, "count", apath);
  if (count != expected)
    doc.fail(field, "accessor " + std::to_string(index) + " with count " + std::to_string(expected) + " (" + what +
                        "), found " + std::to_string(count));
}

// Accessor `index` as floats (components per element given by `use`), after its count is checked.
std::vector<float> read_floats(Document& doc, size_t index, const std::string& field, const AccessorUse& use,
                               size_t expected_count, const char* what) {
  expect_count(doc, index, field, expected_count, what);
  std::vector<float> out;
  const size_t components = static_cast<size_t>(use.components);
  decode_accessor(
      doc, index, field, use, expected_count,
      [&](size_t i, int c, const unsigned char* p, int type, bool normalized) {
        out[i * components + static_cast<size_t>(c)] = decode_component(p, type, normalized);
      },
      [&](size_t count) { out.resize(count * components); });
  for (size_t i = 0; i < out.size(); ++i)
    if (!std::isfinite(out[i]))
      doc.fail(field, "finite values (element " + std::to_string(i / components) + " is not)");
  return out;
}

// The weights of every morph target of the mesh (frame_count x #targets). Returns the output field.
std::string read_weights(Document& doc, size_t animation, size_t node, const Clip& clip, ClipNode& out) {
  const std::string apath = "animations[" + std::to_string(animation) + "]";
  const json& a = doc.array("animations")[animation];
  const std::optional<size_t> channel = weights_channel(doc, animation, node);
  if (!channel) doc.fail(apath + ".channels", "a channel with target.path \"weights\" on node " + std::to_string(node));
  const std::string cpath = apath + ".channels[" + std::to_string(*channel) + "]";
  const size_t sampler_index = doc.unsigned_member((*Document::member(a, "channels"))[*channel], "sampler", cpath);
  const json* samplers = Document::member(a, "samplers");
  if (!samplers || !samplers->is_array() || sampler_index >= samplers->size())
    doc.fail(cpath + ".sampler", "a sampler of " + apath + ".samplers, found " + std::to_string(sampler_index));
  const std::string spath = apath + ".samplers[" + std::to_string(sampler_index) + "]";
  const json& sampler = (*samplers)[sampler_index];
  if (!sampler.is_object()) doc.fail(spath, "an object");
  if (const json* interpolation = Document::member(sampler, "interpolation");
      interpolation && *interpolation != "LINEAR" && *interpolation != "STEP")
    doc.fail(spath + ".interpolation", "LINEAR or STEP (one value per frame), found " + interpolation->dump());

  const size_t frames = static_cast<size_t>(clip.frame_count);
  const std::string input_field = spath + ".input";
  const std::vector<float> times = read_floats(doc, doc.reference(sampler, "input", spath, "accessors"), input_field,
                                               kTimesUse, frames, "extras.oris_clip.frame_count");
  for (size_t i = 0; i < frames; ++i) {
    const double expected = (double(clip.start_frame) + double(i) - double(clip.time_origin_frame)) / clip.fps;
    const double tolerance = 1e-3 / clip.fps + 4.0 * std::numeric_limits<float>::epsilon() * std::abs(expected);
    if (!(std::abs(double(times[i]) - expected) <= tolerance))
      doc.fail(input_field, "time " + std::to_string(expected) + " s for sample " + std::to_string(i) +
                                " ((start_frame + i - time_origin_frame) / fps of extras.oris_clip), found " +
                                std::to_string(times[i]));
  }
  const size_t targets = out.mesh.target_count();
  out.weights = read_floats(doc, doc.reference(sampler, "output", spath, "accessors"), spath + ".output", kWeightsUse,
                            frames * targets, "frame_count x #morph targets");
  return spath + ".output";
}

// A non-negative finite number member (mm), required.
double millimetres_member(const Document& doc, const json& object, const char* key, const std::string& path,
                          bool positive) {
  const json* v = Document::member(object, key);
  if (!v || !v->is_number() || !std::isfinite(v->get<double>()) || v->get<double>() < 0 ||
      (positive && v->get<double>() == 0))
    doc.fail(path + "." + key, std::string(positive ? "a positive" : "a non-negative") +
                                   " number of millimetres, found " + (v ? v->dump() : std::string("nothing")));
  return v->get<double>();
}

// The bytes the bufferViews of accessor `index` take (dense view, sparse indices and values), each
// view counted once. The accessor was decoded already, so its references are valid.
size_t accessor_view_bytes(Document& doc, size_t index, std::set<size_t>& counted) {
  const json& a = doc.array("accessors").at(index);
  std::vector<size_t> views;
  if (Document::member(a, "bufferView")) views.push_back(doc.unsigned_member(a, "bufferView", ""));
  if (const json* sparse = Document::member(a, "sparse"))
    for (const char* part : {"indices", "values"})
      if (const json* p = Document::member(*sparse, part)) views.push_back(doc.unsigned_member(*p, "bufferView", ""));
  size_t bytes = 0;
  for (size_t view : views)
    if (counted.insert(view).second) bytes += doc.unsigned_member(doc.array("bufferViews").at(view), "byteLength", "");
  return bytes;
}

// Moves the portable corrective targets of nodes[node] (meshes[mesh_index].extras.oris_portable_correctives,
// or for nodes[0] extras.oris_clip.portable_correctives) off the mesh and the weights into clip.portable,
// after checking they are what clip.h says.
void split_portable(Document& doc, size_t node, size_t mesh_index, const std::string& weights_field, int frame_count,
                    ClipNode& clip) {
  const std::string mpath = "meshes[" + std::to_string(mesh_index) + "]";
  const json& mesh_json = doc.array("meshes").at(mesh_index);
  const json* mesh_extras = Document::member(mesh_json, "extras");
  const json* pc = mesh_extras && mesh_extras->is_object() ? Document::member(*mesh_extras, "oris_portable_correctives")
                                                           : nullptr;
  std::string path = mpath + ".extras.oris_portable_correctives";
  if (!pc && node == 0) {  // nodes[0]: the one-node clip's place, the root extras
    path = "extras.oris_clip.portable_correctives";
    const json* info = Document::member(*Document::member(doc.root(), "extras"), "oris_clip");
    pc = Document::member(*info, "portable_correctives");
  }
  if (!pc) return;
  if (!pc->is_object()) doc.fail(path, "an object {first_target, targets, max_error_mm}");
  const size_t total = clip.mesh.target_count();
  const size_t first = doc.unsigned_member(*pc, "first_target", path);
  const size_t count = doc.unsigned_member(*pc, "targets", path);
  if (first < 1 || count < 1 || first >= total || count != total - first)
    doc.fail(path, "first_target >= 1 and targets >= 1 with first_target + targets = the mesh's " +
                       std::to_string(total) + " morph targets, found " + std::to_string(first) + " + " +
                       std::to_string(count));
  ClipPortableCorrectives portable;
  portable.max_error_mm = millimetres_member(doc, *pc, "max_error_mm", path, false);
  for (size_t k = 0; k < count; ++k) {
    const std::string& name = clip.mesh.target_names[first + k];
    if (name != portable_target_name(k))
      doc.fail(mpath + ".extras.targetNames[" + std::to_string(first + k) + "]",
               "\"" + portable_target_name(k) + "\" (portable corrective target " + std::to_string(k) + " of " + path +
                   "), found \"" + name + "\"");
  }
  const size_t frames = static_cast<size_t>(frame_count);
  std::vector<float> shape_weights;
  shape_weights.reserve(frames * first);
  portable.weights.reserve(frames * count);
  for (size_t f = 0; f < frames; ++f) {
    const auto row = clip.weights.begin() + long(f * total);
    shape_weights.insert(shape_weights.end(), row, row + long(first));
    for (size_t k = 0; k < count; ++k) {
      const float w = row[long(first + k)];
      if (k == 0 ? w != 1.0f : !(w >= -kPortableWeightSlack && w <= 1.0f + kPortableWeightSlack))
        doc.fail(weights_field, std::string(k == 0 ? "weight 1 for the portable offset target"
                                                   : "weights in [0, 1] for "
                                                     "portable corrective targets") +
                                    " (frame " + std::to_string(f) + ", target " + std::to_string(first + k) +
                                    "), found " + std::to_string(w));
      portable.weights.push_back(w);
    }
  }
  clip.weights = std::move(shape_weights);

  // Stored bytes of the portable targets' accessors, for `oris inspect`.
  std::set<size_t> counted;
  if (const json* primitives = Document::member(mesh_json, "primitives"); primitives && primitives->is_array())
    for (const json& primitive : *primitives)
      if (const json* targets = Document::member(primitive, "targets"); targets && targets->is_array())
        for (size_t k = first; k < targets->size(); ++k)
          if (Document::member((*targets)[k], "POSITION"))
            portable.file_bytes +=
                accessor_view_bytes(doc, doc.unsigned_member((*targets)[k], "POSITION", ""), counted);

  portable.target_deltas.assign(std::make_move_iterator(clip.mesh.target_deltas.begin() + long(first)),
                                std::make_move_iterator(clip.mesh.target_deltas.end()));
  clip.mesh.target_deltas.resize(first);
  clip.mesh.target_names.resize(first);
  clip.portable = std::move(portable);
}

void read_correctives(Document& doc, size_t node, int frame_count, ClipNode& clip) {
  const std::string npath = "nodes[" + std::to_string(node) + "]";
  const json* extensions = Document::member(doc.array("nodes")[node], "extensions");
  const json* ext = extensions ? Document::member(*extensions, kCorrectiveExtension) : nullptr;
  if (!ext) return;
  const std::string epath = npath + ".extensions." + kCorrectiveExtension;
  if (!ext->is_object()) doc.fail(epath, "an object");
  const json* version = Document::member(*ext, "version");
  if (!version || !version->is_number_integer() || version->get<int64_t>() != 1)
    doc.fail(epath + ".version", "1, found " + (version ? version->dump() : std::string("nothing")));
  const json* codec = Document::member(*ext, "codec");
  if (!codec || (*codec != kRawCodec && *codec != kPcaResidualCodec))
    doc.fail(epath + ".codec", "\"raw\" or \"pca_residual\" (the codecs this reader knows), found " +
                                   (codec ? codec->dump() : "nothing"));

  ClipCorrectives correctives;
  const std::string vfield = epath + ".vertices";
  const size_t vertices_index = doc.reference(*ext, "vertices", epath, "accessors");
  const json& va = doc.array("accessors").at(vertices_index);
  const size_t count = doc.unsigned_member(va, "count", "accessors[" + std::to_string(vertices_index) + "]");
  const size_t v = clip.mesh.vertex_count();
  if (count < 1 || count > v)
    doc.fail(vfield, "1.." + std::to_string(v) + " corrective vertices, found " + std::to_string(count));
  decode_accessor(
      doc, vertices_index, vfield, kVerticesUse, count,
      [&](size_t i, int, const unsigned char* p, int type, bool) {
        const uint32_t index = decode_unsigned(p, type);
        if (index >= v)
          doc.fail(vfield, "vertex indices below " + std::to_string(v) + ", element " + std::to_string(i) + " is " +
                               std::to_string(index));
        if (i > 0 && index <= correctives.vertices[i - 1])
          doc.fail(vfield, "strictly increasing vertex indices (element " + std::to_string(i) + ")");
        correctives.vertices[i] = index;
      },
      [&](size_t n) { correctives.vertices.resize(n); });
  correctives.codec = codec->get<std::string>();
  if (correctives.codec == kRawCodec) {
    correctives.deltas = read_floats(doc, doc.reference(*ext, "deltas", epath, "accessors"), epath + ".deltas",
                                     kDeltasUse, static_cast<size_t>(frame_count) * count,
                                     "frame_count x #corrective vertices");
  } else {  // pca_residual: the stream's bufferView, parsed (every section and residual entry checked)
    const std::string sfield = epath + ".stream";
    size_t stride = 0;
    const Bytes bytes = doc.buffer_view(doc.reference(*ext, "stream", epath, "bufferViews"), &stride);
    if (stride != 0) doc.fail(sfield, "a bufferView without byteStride (the stream is plain bytes)");
    oris::CorrectiveStream stream;
    std::string error;
    if (!stream.parse(bytes.data, bytes.size, &error)) doc.fail(sfield, "a valid corrective stream: " + error);
    if (stream.frame_count() != frame_count)
      doc.fail(sfield, "frame_count " + std::to_string(frame_count) + " (extras.oris_clip.frame_count), found " +
                           std::to_string(stream.frame_count()));
    if (size_t(stream.vertex_count()) != count)
      doc.fail(sfield, "vertex_count " + std::to_string(count) + " (the count of " + vfield + "), found " +
                           std::to_string(stream.vertex_count()));
    correctives.stream.assign(reinterpret_cast<const char*>(bytes.data), bytes.size);
    correctives.tolerance_mm = millimetres_member(doc, *ext, "tolerance_mm", epath, true);
    correctives.max_error_mm = millimetres_member(doc, *ext, "max_error_mm", epath, false);
  }
  clip.correctives = std::move(correctives);
}

// nodes[node] with its mesh, weights, portable targets and correctives.
ClipNode read_node(Document& doc, size_t animation, size_t node, const Clip& clip) {
  ClipNode out;
  const std::string npath = "nodes[" + std::to_string(node) + "]";
  const json& n = doc.array("nodes")[node];
  if (!n.is_object()) doc.fail(npath, "an object");
  const json* name = Document::member(n, "name");
  out.node_name = name && name->is_string() ? name->get<std::string>() : "";
  const size_t mesh_index = doc.reference(n, "mesh", npath, "meshes");
  out.mesh = read_mesh_at(doc, mesh_index);
  if (out.mesh.target_count() == 0) doc.fail(npath + ".mesh", "a mesh with morph targets (the clip's weights)");
  const std::string weights_field = read_weights(doc, animation, node, clip, out);
  split_portable(doc, node, mesh_index, weights_field, clip.frame_count, out);
  read_correctives(doc, node, clip.frame_count, out);
  return out;
}

Clip read_document(Document& doc, const std::string& node_name) {
  Clip clip;
  read_clip_extras(doc, clip);
  const size_t animation = find_performance(doc);
  const size_t first = select_node(doc, animation, node_name);
  static_cast<ClipNode&>(clip) = read_node(doc, animation, first, clip);
  if (!node_name.empty()) return clip;
  // Every other node with a mesh that "performance" drives, in file order. Each has a mesh of its own
  // (so a hostile file cannot make one mesh's bytes count many times).
  const json& nodes = doc.array("nodes");
  std::set<size_t> meshes = {doc.reference(nodes[first], "mesh", "nodes[" + std::to_string(first) + "]", "meshes")};
  for (size_t i = 0; i < nodes.size(); ++i) {
    if (i == first || !nodes[i].is_object() || !Document::member(nodes[i], "mesh") ||
        !weights_channel(doc, animation, i))
      continue;
    const std::string npath = "nodes[" + std::to_string(i) + "]";
    if (!meshes.insert(doc.reference(nodes[i], "mesh", npath, "meshes")).second)
      doc.fail(npath + ".mesh", "a mesh no other animated node uses");
    ClipNode node = read_node(doc, animation, i, clip);
    if (clip.find_node(node.node_name) >= 0)
      doc.fail("nodes[" + std::to_string(i) + "].name",
               "a name no other animated node has, found \"" + node.node_name + "\" twice");
    clip.more_nodes.push_back(std::move(node));
  }
  return clip;
}

}  // namespace

Clip read_clip_from_memory(const std::string& bytes, const std::string& path_for_errors, const std::string& node_name) {
  namespace fs = std::filesystem;
  Document doc(path_for_errors, fs::path(path_for_errors).parent_path().string());
  try {
    doc.parse(bytes);
    return read_document(doc, node_name);
  } catch (const GltfError&) {
    throw;
  } catch (const std::bad_alloc&) {
    throw;
  } catch (const std::exception& e) {  // a JSON type error or similar not foreseen: still an input error
    throw GltfError(path_for_errors, "", std::string("a valid clip file (") + e.what() + ")");
  }
}

Clip read_clip(const std::string& path, const std::string& node_name) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (fs::is_directory(path, ec)) throw GltfError(path, "", "a clip .glb file, found a folder");
  std::ifstream in(path, std::ios::binary | std::ios::ate);
  if (!in) throw GltfError(path, "", "a readable clip .glb file (it could not be opened)");
  const std::streamoff size = in.tellg();
  if (size < 0) throw GltfError(path, "", "a readable clip .glb file (its size is unknown)");
  std::string bytes(static_cast<size_t>(size), '\0');  // the file's real size: read once, no copy
  in.seekg(0);
  if (!in.read(bytes.data(), size)) throw GltfError(path, "", "a readable clip .glb file (reading failed)");
  return read_clip_from_memory(bytes, path, node_name);
}

}  // namespace oris::gltf
