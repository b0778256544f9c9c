#include "corrective_flags.h"

#include <algorithm>

#include "oris/corrective_stream.h"

using namespace oris::importer;

namespace oris::cli {

void add_corrective_flags(ArgParser& args, const CorrectiveFlags& which) {
  const ClipCorrectiveOptions d;
  const auto def = [&](const std::string& builtin) {
    return " (default: " + (which.defaults.empty() ? builtin : which.defaults) + ")";
  };
  args.option("corrective-codec", "pca_residual|raw",
              "how the clip stores the exact correctives: a PCA basis plus a residual bounded by "
              "--corrective-tolerance-mm, or raw float32 deltas" + def(gltf::corrective_codec_name(d.codec)));
  args.option("corrective-tolerance-mm", "T",
              "pca_residual: the max per-vertex error of every frame's corrective, mm" + def("0.1"));
  if (which.rank)
    args.option("corrective-rank", "N|auto",
                "pca_residual: the basis rank (auto: the smallest stream of ranks 0, 8, ... 48)" + def("auto"));
  if (which.portable) {
    args.option("portable-tolerance-mm", "T",
                "the max per-vertex error of the portable corrective morph targets (what a viewer without the oris "
                "extension shows), mm" + def("0.5"));
    args.flag("no-portable", "no portable corrective morph targets (viewers then play the blendshapes only)");
  }
}

ClipCorrectiveOptions parse_corrective_flags(const ArgParser& args, const CorrectiveFlags& which,
                                             const std::string& command, ClipCorrectiveOptions o) {
  if (args.has("corrective-codec")) {
    const std::string name = args.get("corrective-codec");
    const auto codec = gltf::parse_corrective_codec(name);
    if (!codec)
      throw UsageError(command + ": --corrective-codec must be " + gltf::corrective_codec_choices() + ", got \"" +
                       name + "\"");
    o.codec = *codec;
  }
  if (args.has("corrective-tolerance-mm")) {
    o.encode.tolerance_mm = args.get_double("corrective-tolerance-mm");
    if (!(o.encode.tolerance_mm > 0.0)) throw UsageError(command + ": --corrective-tolerance-mm must be > 0");
  }
  if (which.rank && args.has("corrective-rank") && args.get("corrective-rank") != "auto") {
    const long rank = args.get_int("corrective-rank");
    if (rank < 0 || rank > static_cast<long>(CorrectiveStream::kMaxRank))
      throw UsageError(command + ": --corrective-rank must be auto or in 0.." +
                       std::to_string(CorrectiveStream::kMaxRank));
    o.encode.rank = static_cast<int>(rank);
    o.encode.max_rank = std::max(o.encode.max_rank, o.encode.rank);
  }
  if (which.portable) {
    if (args.has("portable-tolerance-mm")) {
      o.encode.portable_tolerance_mm = args.get_double("portable-tolerance-mm");
      if (!(o.encode.portable_tolerance_mm > 0.0)) throw UsageError(command + ": --portable-tolerance-mm must be > 0");
    }
    if (args.has("no-portable")) o.encode.portable = false;
  }
  return o;
}

}  // namespace oris::cli
