// A .glb split into its JSON document and BIN chunk payload and joined back, for tests that edit a
// written file's JSON (a field renamed, an index broken) and check what the reader says.
#pragma once

#include <cstdint>
#include <cstring>
#include <nlohmann/json.hpp>
#include <string>

namespace oris::test {

struct GlbParts {
  nlohmann::json doc;
  std::string bin;
};

// The GLB's JSON chunk and its BIN chunk payload (the GLB must be well formed: no checks).
inline GlbParts split_glb(const std::string& glb) {
  uint32_t json_length, bin_length;
  std::memcpy(&json_length, glb.data() + 12, 4);
  std::memcpy(&bin_length, glb.data() + 20 + json_length, 4);
  return {nlohmann::json::parse(glb.substr(20, json_length)), glb.substr(28 + json_length, bin_length)};
}

// A GLB of the (possibly edited) parts: JSON padded with spaces to 4 bytes, then the BIN chunk.
inline std::string join_glb(const GlbParts& parts) {
  std::string text = parts.doc.dump();
  while (text.size() % 4) text.push_back(' ');
  std::string out = "glTF";
  auto u32 = [&](uint32_t v) { out.append(reinterpret_cast<const char*>(&v), 4); };
  u32(2);
  u32(static_cast<uint32_t>(28 + text.size() + parts.bin.size()));
  u32(static_cast<uint32_t>(text.size()));
  u32(0x4E4F534Au);
  out += text;
  u32(static_cast<uint32_t>(parts.bin.size()));
  u32(0x004E4942u);
  return out + parts.bin;
}

}  // namespace oris::test
