#include "oris/gltf/corrective_codec.h"

namespace oris::gltf {

const char* corrective_codec_name(CorrectiveCodec codec) {
  return codec == CorrectiveCodec::kPcaResidual ? "pca_residual" : "raw";
}

std::optional<CorrectiveCodec> parse_corrective_codec(std::string_view name) {
  if (name == "raw") return CorrectiveCodec::kRaw;
  if (name == "pca_residual") return CorrectiveCodec::kPcaResidual;
  return std::nullopt;
}

const char* corrective_codec_choices() {
  return "pca_residual or raw";
}

}  // namespace oris::gltf
