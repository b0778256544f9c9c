// The oris SDK version.
#pragma once

namespace oris {

// "MAJOR.MINOR.PATCH" of the library linked in.
const char* version();

}  // namespace oris
