#include "oris/importer/formats/registration_io.h"

#include <cmath>

#include "capture_json.h"
#include "oris/importer/core/atomic_file.h"
#include "oris/importer/core/input_error.h"
#include "oris/importer/core/json_fields.h"

namespace oris::importer {

namespace {

constexpr const char* kRegistrationFormat = "oris.registration";
constexpr int kRegistrationVersion = 1;

void check_registration(const Registration& r, const std::string& file) {
  check_rigid_pose(r.rig_to_helmet, file, "rig_to_helmet");
  if (!(r.scale > 0.0 && r.scale <= 1e12))
    throw InputError(file, "scale", "expected helmet units per rig unit, > 0 and at most 1e12, got " + message_number(r.scale));
}

}  // namespace

Registration parse_registration(const std::string& json_text, const std::string& path_for_errors) {
  const nlohmann::json doc = json::parse_json(json_text, path_for_errors);
  const json::JsonField root(doc, path_for_errors, "");
  json::check_header(root, kRegistrationFormat, kRegistrationVersion);
  Registration r;
  r.rig_to_helmet = parse_matrix34(root.required("rig_to_helmet"));
  r.scale = root.required("scale").as_double();
  check_registration(r, path_for_errors);
  return r;
}

Registration read_registration(const std::string& path) { return parse_registration(read_file(path), path); }

std::string format_registration(const Registration& registration) {
  check_registration(registration, "(value being written)");
  nlohmann::ordered_json doc = json::document_header(kRegistrationFormat, kRegistrationVersion);
  doc["rig_to_helmet"] = matrix34_json(registration.rig_to_helmet);
  doc["scale"] = registration.scale;
  return json::format_json(doc);
}

void write_registration(const Registration& registration, const std::string& path) {
  write_file_atomically(path, format_for_file(path, [&] { return format_registration(registration); }));
}

}  // namespace oris::importer
