// Internal to oris_gltf: the checked glTF document behind read_gltf_mesh and read_clip. A parsed
// document (GLB or JSON), its buffers loaded on demand, and accessor decoding where every index, count
// and byte range is checked against what the file holds before anything is read or allocated.
#pragma once

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "oris/gltf/gltf_mesh.h"

namespace oris::gltf::internal {

using json = nlohmann::json;

constexpr int kByte = 5120, kUnsignedByte = 5121, kShort = 5122, kUnsignedShort = 5123, kUnsignedInt = 5125,
              kFloat = 5126;
constexpr size_t kMaxVertices = size_t{1} << 24;       // 16.7M: above that a "mesh" is an attack
constexpr size_t kMaxDecodedFloats = size_t{1} << 28;  // 1 GiB of decoded positions and deltas in all
constexpr std::array<const char*, 1> kSupportedRequiredExtensions = {"KHR_mesh_quantization"};

inline std::string component_type_name(int t) {
  switch (t) {
    case kByte:
      return "BYTE";
    case kUnsignedByte:
      return "UNSIGNED_BYTE";
    case kShort:
      return "SHORT";
    case kUnsignedShort:
      return "UNSIGNED_SHORT";
    case 5124:
      return "INT";
    case kUnsignedInt:
      return "UNSIGNED_INT";
    case kFloat:
      return "FLOAT";
    default:
      return "unknown";
  }
}

inline size_t component_size(int t) {
  switch (t) {
    case kByte:
    case kUnsignedByte:
      return 1;
    case kShort:
    case kUnsignedShort:
      return 2;
    case 5124:
    case kUnsignedInt:
    case kFloat:
      return 4;
    default:
      return 0;
  }
}

inline int type_component_count(const std::string& type) {
  if (type == "SCALAR") return 1;
  if (type == "VEC2") return 2;
  if (type == "VEC3") return 3;
  if (type == "VEC4" || type == "MAT2") return 4;
  if (type == "MAT3") return 9;
  if (type == "MAT4") return 16;
  return 0;
}

// One component at `p` (any alignment) as a float; normalized integers per glTF 2.0 section 3.11.
inline float decode_component(const unsigned char* p, int component_type, bool normalized) {
  switch (component_type) {
    case kFloat: {
      float v;
      std::memcpy(&v, p, 4);
      return v;
    }
    case kByte: {
      int8_t v;
      std::memcpy(&v, p, 1);
      return normalized ? std::max(v / 127.0f, -1.0f) : float(v);
    }
    case kUnsignedByte: {
      uint8_t v = *p;
      return normalized ? v / 255.0f : float(v);
    }
    case kShort: {
      int16_t v;
      std::memcpy(&v, p, 2);
      return normalized ? std::max(v / 32767.0f, -1.0f) : float(v);
    }
    case kUnsignedShort: {
      uint16_t v;
      std::memcpy(&v, p, 2);
      return normalized ? v / 65535.0f : float(v);
    }
    default:
      return 0.0f;
  }
}

inline uint32_t decode_unsigned(const unsigned char* p, int component_type) {
  switch (component_type) {
    case kUnsignedByte:
      return *p;
    case kUnsignedShort: {
      uint16_t v;
      std::memcpy(&v, p, 2);
      return v;
    }
    case kUnsignedInt: {
      uint32_t v;
      std::memcpy(&v, p, 4);
      return v;
    }
    default:
      return 0;
  }
}

inline std::string bytes_text(size_t n) { return std::to_string(n) + (n == 1 ? " byte" : " bytes"); }

// A bounds-checked view of bytes.
struct Bytes {
  const unsigned char* data = nullptr;
  size_t size = 0;
};

inline std::optional<std::vector<unsigned char>> decode_base64(std::string_view text) {
  auto value = [](char c) -> int {
    if (c >= 'A' && c <= 'Z') return c - 'A';
    if (c >= 'a' && c <= 'z') return c - 'a' + 26;
    if (c >= '0' && c <= '9') return c - '0' + 52;
    if (c == '+' || c == '-') return 62;
    if (c == '/' || c == '_') return 63;
    return -1;
  };
  std::vector<unsigned char> out;
  out.reserve(text.size() / 4 * 3);
  uint32_t acc = 0;
  int bits = 0;
  for (char c : text) {
    if (c == '=') break;
    const int v = value(c);
    if (v < 0) return std::nullopt;
    acc = (acc << 6) | static_cast<uint32_t>(v);
    bits += 6;
    if (bits >= 8) {
      bits -= 8;
      out.push_back(static_cast<unsigned char>((acc >> bits) & 0xFF));
    }
  }
  return out;
}

inline std::string percent_decode(const std::string& uri) {
  std::string out;
  for (size_t i = 0; i < uri.size(); ++i) {
    if (uri[i] == '%' && i + 2 < uri.size() && std::isxdigit(static_cast<unsigned char>(uri[i + 1])) &&
        std::isxdigit(static_cast<unsigned char>(uri[i + 2]))) {
      out += static_cast<char>(std::stoi(uri.substr(i + 1, 2), nullptr, 16));
      i += 2;
    } else {
      out += uri[i];
    }
  }
  return out;
}

// The parsed document and the buffers loaded from it, with error helpers that name the file.
class Document {
 public:
  Document(std::string file, std::string base_dir) : file_(std::move(file)), base_dir_(std::move(base_dir)) {}

  [[noreturn]] void fail(const std::string& field, const std::string& expected) const {
    throw GltfError(file_, field, expected);
  }

  // `bytes` must outlive this Document: the GLB BIN chunk is read in place, not copied.
  void parse(const std::string& bytes) {
    std::string_view json_text(bytes);
    if (bytes.size() >= 4 && std::memcmp(bytes.data(), "glTF", 4) == 0) json_text = parse_glb_container(bytes);
    root_ = json::parse(json_text.begin(), json_text.end(), nullptr, /*allow_exceptions=*/false);
    if (root_.is_discarded()) fail("", "valid glTF JSON (the JSON does not parse)");
    if (!root_.is_object()) fail("", "a glTF JSON object at the top level");
    const json* asset = member(root_, "asset");
    const json* version = asset && asset->is_object() ? member(*asset, "version") : nullptr;
    if (!version || !version->is_string()) fail("asset.version", "a string \"2.0\"");
    if (version->get<std::string>().rfind("2.", 0) != 0)
      fail("asset.version", "glTF 2.x, found \"" + version->get<std::string>() + "\"");
    check_required_extensions();
  }

  const json& root() const { return root_; }

  static const json* member(const json& object, const char* key) {
    if (!object.is_object()) return nullptr;
    auto it = object.find(key);
    return it == object.end() ? nullptr : &*it;
  }

  // Array `key` of the root (empty when absent); not an array -> error.
  const json& array(const char* key) const {
    static const json empty = json::array();
    const json* a = member(root_, key);
    if (!a) return empty;
    if (!a->is_array()) fail(key, "an array");
    return *a;
  }

  // A non-negative integer member; `fallback` when absent (nullopt: required).
  size_t unsigned_member(const json& object, const char* key, const std::string& path,
                         std::optional<size_t> fallback = std::nullopt) const {
    const json* v = member(object, key);
    if (!v) {
      if (fallback) return *fallback;
      fail(path + "." + key, "a required non-negative integer (missing)");
    }
    if (v->is_number_unsigned()) return v->get<size_t>();
    if (v->is_number_integer() && v->get<int64_t>() >= 0) return static_cast<size_t>(v->get<int64_t>());
    if (v->is_number_float()) {
      const double d = v->get<double>();
      if (d >= 0 && d < 9.0e15 && d == std::floor(d)) return static_cast<size_t>(d);
    }
    fail(path + "." + key, "a non-negative integer, found " + v->dump());
  }

  // Index `key` of `object` into the root array `array_name`, checked against its size.
  size_t reference(const json& object, const char* key, const std::string& path, const char* array_name) const {
    const size_t index = unsigned_member(object, key, path);
    const size_t n = array(array_name).size();
    if (index >= n)
      fail(path + "." + key, std::string(array_name) + " " + std::to_string(index) + " does not exist (the file has " +
                                 std::to_string(n) + ")");
    return index;
  }

  // The bytes of bufferViews[view], checked against its buffer.
  Bytes buffer_view(size_t view, size_t* stride_out) {
    const std::string path = "bufferViews[" + std::to_string(view) + "]";
    const json& bv = array("bufferViews").at(view);
    if (!bv.is_object()) fail(path, "an object");
    const size_t buffer = reference(bv, "buffer", path, "buffers");
    const size_t offset = unsigned_member(bv, "byteOffset", path, 0);
    const size_t length = unsigned_member(bv, "byteLength", path);
    const size_t stride = unsigned_member(bv, "byteStride", path, 0);
    if (stride != 0 && (stride < 4 || stride > 252 || stride % 4 != 0))
      fail(path + ".byteStride", "a multiple of 4 in 4..252, found " + std::to_string(stride));
    const Bytes bytes = load_buffer(buffer);
    if (offset > bytes.size || length > bytes.size - offset)
      fail(path, "bytes " + std::to_string(offset) + ".." + std::to_string(offset) + "+" + std::to_string(length) +
                     " inside buffer " + std::to_string(buffer) + ", which has " + bytes_text(bytes.size));
    if (stride_out) *stride_out = stride;
    return {bytes.data + offset, length};
  }

 private:
  std::string_view parse_glb_container(const std::string& bytes) {
    auto u32 = [&](size_t at) {
      uint32_t v;
      std::memcpy(&v, bytes.data() + at, 4);
      return v;
    };
    if (bytes.size() < 20) fail("GLB header", "at least 20 bytes, found " + bytes_text(bytes.size()));
    if (u32(4) != 2) fail("GLB header.version", "2, found " + std::to_string(u32(4)));
    const size_t length = u32(8);
    if (length < 20 || length > bytes.size())
      fail("GLB header.length",
           "20 up to the file size " + std::to_string(bytes.size()) + ", found " + std::to_string(length));
    const size_t json_length = u32(12);
    if (u32(16) != 0x4E4F534Au) fail("GLB chunk 0", "a JSON chunk first");
    if (json_length > length - 20)
      fail("GLB chunk 0.chunkLength",
           "at most " + std::to_string(length - 20) + ", found " + std::to_string(json_length));
    size_t at = 20 + json_length;
    while (at + 8 <= length) {  // later chunks: the first BIN chunk is the GLB buffer, others are skipped
      const size_t chunk_length = u32(at);
      const uint32_t chunk_type = u32(at + 4);
      if (chunk_length > length - at - 8)
        fail("GLB chunk at byte " + std::to_string(at), "a chunk length of at most " + std::to_string(length - at - 8) +
                                                            ", found " + std::to_string(chunk_length));
      if (chunk_type == 0x004E4942u && !glb_bin_) {
        glb_bin_ = Bytes{reinterpret_cast<const unsigned char*>(bytes.data()) + at + 8, chunk_length};
      }
      at += 8 + chunk_length;
    }
    return std::string_view(bytes.data() + 20, json_length);
  }

  void check_required_extensions() {
    const json* required = member(root_, "extensionsRequired");
    if (!required) return;
    if (!required->is_array()) fail("extensionsRequired", "an array of extension names");
    std::string unsupported;
    for (const json& e : *required) {
      if (!e.is_string()) fail("extensionsRequired", "an array of extension names");
      const std::string name = e.get<std::string>();
      if (std::find(kSupportedRequiredExtensions.begin(), kSupportedRequiredExtensions.end(), name) ==
          kSupportedRequiredExtensions.end())
        unsupported += (unsupported.empty() ? "" : ", ") + name;
    }
    if (!unsupported.empty())
      fail("extensionsRequired", "unsupported required extension " + unsupported +
                                     " (oris reads KHR_mesh_quantization only; decode the file first, e.g. with "
                                     "gltf-transform)");
  }

  Bytes load_buffer(size_t index) {
    if (views_.size() <= index) {
      views_.resize(array("buffers").size());
      loaded_.resize(array("buffers").size());
    }
    if (views_[index]) return *views_[index];
    const std::string path = "buffers[" + std::to_string(index) + "]";
    const json& b = array("buffers").at(index);
    if (!b.is_object()) fail(path, "an object");
    const size_t length = unsigned_member(b, "byteLength", path);
    const json* uri = member(b, "uri");
    std::vector<unsigned char> data;
    if (!uri) {
      if (index != 0 || !glb_bin_)
        fail(path + ".uri",
             index == 0 ? "a uri (the file has no GLB BIN chunk)" : "a uri (only buffers[0] can be the GLB BIN chunk)");
      if (length > glb_bin_->size)
        fail(path + ".byteLength",
             "at most the GLB BIN chunk's " + bytes_text(glb_bin_->size) + ", found " + std::to_string(length));
      views_[index] = Bytes{glb_bin_->data, length};  // a view into the caller's bytes: no copy
      return *views_[index];
    } else {
      if (!uri->is_string()) fail(path + ".uri", "a string");
      const std::string text = uri->get<std::string>();
      if (text.rfind("data:", 0) == 0) {
        const size_t comma = text.find(',');
        if (comma == std::string::npos || text.substr(0, comma).find(";base64") == std::string::npos)
          fail(path + ".uri", "a base64 data URI");
        auto decoded = decode_base64(std::string_view(text).substr(comma + 1));
        if (!decoded) fail(path + ".uri", "valid base64 data");
        data = std::move(*decoded);
      } else {
        namespace fs = std::filesystem;
        const fs::path file = fs::path(base_dir_) / percent_decode(text);
        std::error_code ec;
        const auto size = fs::file_size(file, ec);
        if (ec) fail(path + ".uri", "a readable file " + file.string() + " (" + ec.message() + ")");
        if (size < length)
          fail(path + ".byteLength",
               std::to_string(length) + " bytes in " + file.string() + ", which has " + bytes_text(size));
        std::ifstream in(file, std::ios::binary);
        data.resize(length);
        if (!in.read(reinterpret_cast<char*>(data.data()), static_cast<std::streamsize>(length)))
          fail(path + ".uri", "a readable file " + file.string());
      }
      if (data.size() < length)
        fail(path + ".byteLength", std::to_string(length) + " bytes, but the data holds " + bytes_text(data.size()));
      data.resize(length);
    }
    loaded_[index] = std::move(data);
    views_[index] = Bytes{loaded_[index].data(), loaded_[index].size()};
    return *views_[index];
  }

  std::string file_, base_dir_;
  json root_;
  std::optional<Bytes> glb_bin_;
  std::vector<std::optional<Bytes>> views_;           // per buffer, once loaded (the GLB chunk or loaded_)
  std::vector<std::vector<unsigned char>> loaded_;    // per buffer: data URI or external file contents
};

// What an accessor may hold where it is used.
struct AccessorUse {
  int components;  // 1 SCALAR, 3 VEC3
  std::vector<int> component_types;
  const char* why;        // "POSITION needs ..." sentence end for errors
  size_t max_count = 0;   // 0: kMaxVertices (4x that for SCALAR indices)
  bool dense_only = false;  // a bufferView is required (sparse on zeros refused): allocation bounded by the file
};

// Decodes accessors[index], dense and/or sparse: `resize(count)` first (zeros), then `put(i, c, bytes,
// component_type, normalized)` for each component present. Returns the element count.
template <class Put, class Resize>
size_t decode_accessor(Document& doc, size_t index, const std::string& field, const AccessorUse& use,
                       std::optional<size_t> expected_count, Put&& put, Resize&& resize) {
  const std::string name = "accessor " + std::to_string(index);
  const std::string apath = "accessors[" + std::to_string(index) + "]";
  const json& a = doc.array("accessors").at(index);
  if (!a.is_object()) doc.fail(field, name + " is not an object");
  const json* type_json = Document::member(a, "type");
  const std::string type = type_json && type_json->is_string() ? type_json->get<std::string>() : "";
  if (type_component_count(type) != use.components)
    doc.fail(field, name + " has type " + (type.empty() ? "(none)" : type) + " but " +
                        (use.components == 1 ? "SCALAR" : "VEC3") + " is expected");
  const int component_type = static_cast<int>(doc.unsigned_member(a, "componentType", apath));
  if (std::find(use.component_types.begin(), use.component_types.end(), component_type) == use.component_types.end())
    doc.fail(field, name + " has componentType " + std::to_string(component_type) + " (" +
                        component_type_name(component_type) + ") but " + use.why);
  const json* normalized_json = Document::member(a, "normalized");
  if (normalized_json && !normalized_json->is_boolean()) doc.fail(apath + ".normalized", "true or false");
  const bool normalized = normalized_json && normalized_json->get<bool>();
  const size_t count = doc.unsigned_member(a, "count", apath);
  if (count == 0) doc.fail(apath + ".count", "at least 1");
  if (expected_count && count != *expected_count)
    doc.fail(field, name + " has count " + std::to_string(count) + " but the primitive has " +
                        std::to_string(*expected_count) + " vertices");
  const size_t max_count =
      use.max_count ? use.max_count : use.components == 1 ? 4 * kMaxVertices : kMaxVertices;  // indices: 3 per triangle
  if (count > max_count) doc.fail(apath + ".count", "at most " + std::to_string(max_count));
  const size_t element_size = component_size(component_type) * static_cast<size_t>(use.components);

  // Dense part: checked before anything is allocated, so a lying count costs nothing.
  Bytes bytes;
  size_t stride = 0, offset = 0;
  const bool dense = Document::member(a, "bufferView") != nullptr;
  if (use.dense_only && !dense) doc.fail(field, name + " needs a bufferView (a dense accessor)");
  if (use.dense_only && Document::member(a, "sparse")) doc.fail(field, name + " must not be sparse");
  if (dense) {
    const size_t view = doc.reference(a, "bufferView", apath, "bufferViews");
    bytes = doc.buffer_view(view, &stride);
    if (stride == 0) stride = element_size;
    if (stride < element_size)
      doc.fail(field, name + " has " + bytes_text(element_size) + " elements but bufferViews[" + std::to_string(view) +
                          "].byteStride is " + std::to_string(stride));
    offset = doc.unsigned_member(a, "byteOffset", apath, 0);
    // Last element ends at offset + (count - 1) * stride + element_size, which must fit in the view.
    if (offset > bytes.size || bytes.size - offset < element_size ||
        (count - 1) > (bytes.size - offset - element_size) / stride)
      doc.fail(field, name + " needs " + std::to_string(count) + " elements of " + bytes_text(element_size) +
                          " every " + bytes_text(stride) + " from byte " + std::to_string(offset) + " of bufferViews[" +
                          std::to_string(view) + "], which has " + bytes_text(bytes.size));
  }
  resize(count);
  if (dense) {
    for (size_t i = 0; i < count; ++i) {
      const unsigned char* p = bytes.data + offset + i * stride;
      for (int c = 0; c < use.components; ++c)
        put(i, c, p + c * component_size(component_type), component_type, normalized);
    }
  }  // else: zeros (the caller's resize filled them), perhaps with sparse values on top

  if (const json* sparse = Document::member(a, "sparse")) {
    const std::string spath = apath + ".sparse";
    if (!sparse->is_object()) doc.fail(spath, "an object");
    const size_t sparse_count = doc.unsigned_member(*sparse, "count", spath);
    if (sparse_count == 0 || sparse_count > count)
      doc.fail(spath + ".count", "1.." + std::to_string(count) + ", found " + std::to_string(sparse_count));
    const json* indices = Document::member(*sparse, "indices");
    const json* values = Document::member(*sparse, "values");
    if (!indices || !indices->is_object()) doc.fail(spath + ".indices", "an object");
    if (!values || !values->is_object()) doc.fail(spath + ".values", "an object");
    const int index_type = static_cast<int>(doc.unsigned_member(*indices, "componentType", spath + ".indices"));
    if (index_type != kUnsignedByte && index_type != kUnsignedShort && index_type != kUnsignedInt)
      doc.fail(spath + ".indices.componentType", "5121, 5123 or 5125, found " + std::to_string(index_type));
    const size_t index_size = component_size(index_type);
    const Bytes index_bytes =
        doc.buffer_view(doc.reference(*indices, "bufferView", spath + ".indices", "bufferViews"), nullptr);
    const size_t index_offset = doc.unsigned_member(*indices, "byteOffset", spath + ".indices", 0);
    if (index_offset > index_bytes.size || (index_bytes.size - index_offset) / index_size < sparse_count)
      doc.fail(spath + ".indices", std::to_string(sparse_count) + " indices of " + bytes_text(index_size) +
                                       " from byte " + std::to_string(index_offset) + " of a bufferView of " +
                                       bytes_text(index_bytes.size));
    const Bytes value_bytes =
        doc.buffer_view(doc.reference(*values, "bufferView", spath + ".values", "bufferViews"), nullptr);
    const size_t value_offset = doc.unsigned_member(*values, "byteOffset", spath + ".values", 0);
    if (value_offset > value_bytes.size || (value_bytes.size - value_offset) / element_size < sparse_count)
      doc.fail(spath + ".values", std::to_string(sparse_count) + " values of " + bytes_text(element_size) +
                                      " from byte " + std::to_string(value_offset) + " of a bufferView of " +
                                      bytes_text(value_bytes.size));
    for (size_t k = 0; k < sparse_count; ++k) {
      const uint32_t target = decode_unsigned(index_bytes.data + index_offset + k * index_size, index_type);
      if (target >= count)
        doc.fail(spath + ".indices", "index " + std::to_string(k) + " is " + std::to_string(target) +
                                         " but the accessor has count " + std::to_string(count));
      const unsigned char* p = value_bytes.data + value_offset + k * element_size;
      for (int c = 0; c < use.components; ++c)
        put(target, c, p + c * component_size(component_type), component_type, normalized);
    }
  }
  return count;
}

// The mesh meshes[mesh_index] of `doc` (its primitives, targets and extras), decoded and checked.
GltfMesh read_mesh_at(Document& doc, size_t mesh_index);

}  // namespace oris::gltf::internal
