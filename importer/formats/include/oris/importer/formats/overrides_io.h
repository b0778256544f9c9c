// Reading, validating and writing animator overrides (`oris.overrides`, spec/formats.md). Errors:
// InputError naming the file and the JSON path; writing is atomic. Pure functions.
#pragma once

#include <string>
#include <vector>

#include "oris/importer/formats/overrides.h"

namespace oris::importer {

// Parses and checks an overrides file on its own: header, types, known modes (an unknown mode is an
// error naming it), value present unless muting, finite numbers (value and amount within +-1000), frames [first, last] with
// first <= last, fades >= 0. Throws InputError naming the file and the JSON path.
Overrides read_overrides(const std::string& path);
Overrides parse_overrides(const std::string& json_text, const std::string& path_for_errors);

// The mesh-free checks of the reader on an in-memory value.
void validate_overrides(const Overrides& overrides, const std::string& path_for_errors);

// Checks every target against `targets` (the clip's blendshape names) and every non-empty node
// against `nodes` (e.g. {"actor", "creature"}); an unknown one is an error naming it.
void validate_overrides_against(const Overrides& overrides, const std::vector<std::string>& targets,
                                const std::vector<std::string>& nodes, const std::string& path_for_errors);

// The overrides whose `frames` range lies entirely outside a clip's frames [first, last] (they have no
// effect on it), each as "layers[i].overrides[j] (TARGET, frames A..B)": for a warning.
std::vector<std::string> overrides_outside_frames(const Overrides& overrides, int first, int last);

// Writes the overrides as JSON, atomically.
void write_overrides(const Overrides& overrides, const std::string& path);
std::string format_overrides(const Overrides& overrides);

}  // namespace oris::importer
