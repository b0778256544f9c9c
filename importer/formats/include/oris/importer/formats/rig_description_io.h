// Reading, validating and writing rig descriptions (`oris.rig`, spec/formats.md). Errors: InputError
// naming the file and the JSON path; writing is atomic. Pure functions (safe to call concurrently).
#pragma once

#include <string>

#include "oris/importer/formats/blendshape_rig.h"
#include "oris/importer/formats/rig_description.h"

namespace oris::importer {

// Parses and validates a rig description on its own (types, ranges that need no mesh, unique marker
// names, barycentric weights summing to 1, ...). Throws InputError naming `path` and the JSON path.
RigDescription read_rig_description(const std::string& path);
RigDescription parse_rig_description(const std::string& json_text, const std::string& path_for_errors);

// Checks `desc` against its mesh: every vertex index below the vertex count, marker triangles real,
// bounds naming real shapes. Throws InputError naming `path_for_errors`.
void validate_rig_description(const RigDescription& desc, const BlendshapeRig& rig, const std::string& path_for_errors);

// Writes `desc` as JSON, atomically.
void write_rig_description(const RigDescription& desc, const std::string& path);
std::string format_rig_description(const RigDescription& desc);

}  // namespace oris::importer
