// The registration file `NAME.registration.json` (spec/formats.md): {"format": "oris.registration",
// "version": 1, "rig_to_helmet": [[...3x4...]], "scale": s}. Errors: InputError naming the file and the
// field (R not a rotation to 1e-6, a scale that is not a positive finite number).
#pragma once

#include <string>

#include "oris/importer/formats/registration.h"

namespace oris::importer {

Registration read_registration(const std::string& path);
Registration parse_registration(const std::string& json_text, const std::string& path_for_errors);
std::string format_registration(const Registration& registration);
void write_registration(const Registration& registration, const std::string& path);

}  // namespace oris::importer
