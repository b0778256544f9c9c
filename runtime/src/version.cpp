#include "oris/version.h"

namespace oris {

const char* version() { return ORIS_VERSION_STRING; }

}  // namespace oris
