// The overrides' plain types live in the runtime (sdk/include/oris/overrides.h), shared by the
// importer's reader and writer (overrides_io.h) and the runtime that applies them.
#pragma once

#include "oris/overrides.h"
