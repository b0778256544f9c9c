# oris_runtime: the in-game library. Depends on the C++ standard library only.
file(GLOB ORIS_RUNTIME_SOURCES CONFIGURE_DEPENDS src/*.cpp)
add_library(oris_runtime STATIC ${ORIS_RUNTIME_SOURCES})
target_include_directories(oris_runtime PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/sdk/include> $<INSTALL_INTERFACE:include>)
set_target_properties(oris_runtime PROPERTIES CXX_STANDARD 17)  # C++17, so engines still on C++17 can link it
target_compile_definitions(oris_runtime PRIVATE ORIS_VERSION_STRING="${PROJECT_VERSION}")
# Lets the normals' sqrt and select vectorize (the runtime never reads errno or FP exception flags;
# IEEE results are unchanged).
target_compile_options(oris_runtime PRIVATE $<$<CXX_COMPILER_ID:GNU,Clang,AppleClang>:-fno-math-errno -fno-trapping-math>)

# oris_runtime_internal: oris_runtime plus its private headers (runtime/src: node_layout.h, ...), for the
# tests and benchmarks that check the internals. Never installed or exported: the package's include
# directory holds sdk/include only.
add_library(oris_runtime_internal INTERFACE)
target_include_directories(oris_runtime_internal INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(oris_runtime_internal INTERFACE oris_runtime)

# oris_gltf: glTF 2.0 loading and writing (tinygltf), its own library so the runtime core never sees JSON.
# It links the runtime core to validate the corrective stream a clip carries.
file(GLOB ORIS_GLTF_SOURCES CONFIGURE_DEPENDS gltf/src/*.cpp)
add_library(oris_gltf STATIC ${ORIS_GLTF_SOURCES})
target_include_directories(oris_gltf PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/gltf/include> $<INSTALL_INTERFACE:include>)
target_link_libraries(oris_gltf PUBLIC oris_runtime PRIVATE TinyGLTF::TinyGLTF nlohmann_json::nlohmann_json)

# oris_runtime_gltf: loads a clip .glb into the runtime's playback data (oris_gltf's checked reader).
file(GLOB ORIS_RUNTIME_GLTF_SOURCES CONFIGURE_DEPENDS loader/src/*.cpp)
if(ORIS_RUNTIME_GLTF_SOURCES)
  add_library(oris_runtime_gltf STATIC ${ORIS_RUNTIME_GLTF_SOURCES})
  target_include_directories(oris_runtime_gltf PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/loader/include>
                             $<INSTALL_INTERFACE:include>)
  target_link_libraries(oris_runtime_gltf PUBLIC oris_runtime PRIVATE oris_gltf)
  add_subdirectory(capi)  # oris_c (the C API) and the installed CMake package
endif()
