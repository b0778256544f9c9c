// CorrectiveCodec: how a clip stores its exact correctives (ORIS_corrective_deltas.codec, formats.md):
// kRaw, float32 deltas; kPcaResidual, the runtime's exact stream (oris/corrective_stream.h). The one
// place the file's spellings ("raw", "pca_residual") live: corrective_codec_name() writes them,
// parse_corrective_codec() reads them back (nullopt for anything else). Pure functions, thread-safe.
#pragma once

#include <optional>
#include <string_view>

namespace oris::gltf {

enum class CorrectiveCodec { kRaw, kPcaResidual };

const char* corrective_codec_name(CorrectiveCodec codec);
std::optional<CorrectiveCodec> parse_corrective_codec(std::string_view name);

// "raw or pca_residual": the accepted spellings, for messages.
const char* corrective_codec_choices();

}  // namespace oris::gltf
