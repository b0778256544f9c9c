// The `oris eval --plot` picture: vertex error per frame, one colour per region, mean as a thick line
// and max as a thin one, in mm, with the overall mean / p99 / max of each region in the legend.
#pragma once

#include <string>

#include "oris/importer/solve/vertex_error.h"

namespace oris::cli {

// Writes the plot as a PNG, atomically. 1400 x 560 pixels.
void write_error_plot(const importer::VertexErrorReport& report, const std::string& path);

}  // namespace oris::cli
