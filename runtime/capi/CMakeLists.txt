# oris_c: the C API (sdk/include/oris/oris.h), a thin layer over oris_runtime and oris_runtime_gltf.
# Built as C++17 like the runtime; exported as oris::oris by the package (sdk/cmake/oris_package.cmake).
add_library(oris_c STATIC oris_c.cpp)
target_link_libraries(oris_c PUBLIC oris_runtime PRIVATE oris_runtime_gltf)
set_target_properties(oris_c PROPERTIES CXX_STANDARD 17)

include(${PROJECT_SOURCE_DIR}/sdk/cmake/oris_package.cmake)
