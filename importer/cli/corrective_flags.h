// The flags that say how a clip stores its correctives, shared by `oris solve`, `oris merge` and
// `oris retarget`: --corrective-codec, --corrective-tolerance-mm, and where the command has them
// --corrective-rank, --portable-tolerance-mm and --no-portable. A flag that is not given keeps the
// command's default (solve and merge: ClipCorrectiveOptions{}; retarget: the actor clip's own).
// Errors: UsageError (exit 2) naming the flag and what it takes.
#pragma once

#include <string>

#include "arg_parser.h"
#include "oris/importer/codec/clip_corrective_encoding.h"

namespace oris::cli {

struct CorrectiveFlags {
  bool rank = true;      // --corrective-rank
  bool portable = true;  // --portable-tolerance-mm, --no-portable
  std::string defaults;  // how the help says the defaults are chosen ("" : the built-in values)
};

void add_corrective_flags(ArgParser& args, const CorrectiveFlags& which);

// `defaults` with the given flags applied, checked; `command` ("oris solve") prefixes the messages.
importer::ClipCorrectiveOptions parse_corrective_flags(const ArgParser& args, const CorrectiveFlags& which,
                                             const std::string& command, importer::ClipCorrectiveOptions defaults);

}  // namespace oris::cli
