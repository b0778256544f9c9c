// Reading and writing performance clips from the `oris` subcommands: oris_gltf's GltfError becomes
// InputError (exit 1 naming the file and field), and writing is atomic.
#pragma once

#include <string>

#include "oris/gltf/clip.h"

namespace oris::cli {

gltf::Clip read_clip_file(const std::string& path);
// Encodes `clip` and writes it to `path` atomically.
void write_clip_file(const gltf::Clip& clip, const std::string& path);

}  // namespace oris::cli
