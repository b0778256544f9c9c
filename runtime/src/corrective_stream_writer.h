// The writer side of the exact corrective stream (codec "pca_residual", byte layout in
// oris/corrective_stream.h): the importer's corrective encoder builds its streams with these, and so do
// the tests and the fuzzer's seed corpus. A game only parses and decodes streams, so this header is
// private to oris_runtime (runtime/src, never installed); its users reach it through the
// oris_runtime_internal CMake target. The code is in corrective_stream.cpp, beside the decoder whose
// byte encoding it shares. Nothing here validates: parse() the result to check it. Pure functions of
// their arguments, safe on any thread; they allocate. C++17, standard library only.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace oris {

// Builds stream bytes from their parts (the encoder's last step). basis16 / basis8 column-major.
std::string build_corrective_stream(uint32_t frame_count, uint32_t vertex_count, uint32_t int16_columns,
                                    float grid_step_m, const std::vector<float>& mean,
                                    const std::vector<float>& column_scale, const std::vector<int16_t>& basis16,
                                    const std::vector<int8_t>& basis8, const std::vector<float>& coefficients,
                                    const std::vector<uint32_t>& residual_offsets,
                                    const std::vector<uint8_t>& residual);

// Appends one frame's residual entries (the layout of oris/corrective_stream.h) for the rounded residual
// q (C x 3 integers, row-major): only vertices with a non-zero q are written. Returns the number of entries.
uint32_t append_frame_residual(const std::vector<int32_t>& q, std::vector<uint8_t>& residual);

}  // namespace oris
