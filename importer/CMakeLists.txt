# The importer: one static library per subsystem folder. A library's public headers are in
# <folder>/include/oris/importer/<folder>/, its sources and private headers in <folder>/src. Only the
# libraries a target links put their headers on its include path, so a file that reaches past the
# arrows of docs/architecture.md ("Who may use whom") does not compile; tests/cmake/include_arrows.cmake
# checks every include against that table as well.

# oris_importer_subsystem(NAME [PUBLIC deps...] [PRIVATE deps...]): oris_importer_<NAME> from <NAME>/src/*.cpp.
function(oris_importer_subsystem name)
  file(GLOB sources CONFIGURE_DEPENDS ${name}/src/*.cpp)
  add_library(oris_importer_${name} STATIC ${sources})
  target_include_directories(oris_importer_${name} PUBLIC ${name}/include PRIVATE ${name}/src)
  target_link_libraries(oris_importer_${name} ${ARGN})
endfunction()

# core: errors, atomic files and commit groups, progress, JSON fields, the pinhole camera and its math,
# mesh types and topology, sphere fit, triangulation, the worker pool, error summaries.
oris_importer_subsystem(core PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json)
# formats: every file format's types, reader, validator and writer (capture, point cache, weights CSV,
# overrides, rig description, glTF and OBJ rigs).
oris_importer_subsystem(formats PUBLIC oris_importer_core oris_gltf oris_runtime)
# footage: reading (and writing) what the helmet cameras filmed: PNG/JPEG frame sequences and videos.
oris_importer_subsystem(footage PUBLIC oris_importer_core opencv_core PRIVATE opencv_imgcodecs opencv_imgproc opencv_videoio)
# calibrate: the lens and helmet calibration from chessboard or ChArUco board images (OpenCV's calib3d and
# aruco).
oris_importer_subsystem(calibrate PUBLIC oris_importer_formats opencv_core PRIVATE opencv_calib3d opencv_imgproc opencv_aruco)
# rig: the procedural face, ICT-FaceKit annotation, the creature sculpt.
oris_importer_subsystem(rig PUBLIC oris_importer_formats)
# solve: the per-frame solver of the paper (docs/solve.md) and the vertex error it is measured by.
oris_importer_subsystem(solve PUBLIC oris_importer_formats)
# codec: the corrective encoder, its frame sources, and how a clip stores a shot's correctives.
# oris_runtime_internal (private): the encoder writes its streams with the runtime's writer.
oris_importer_subsystem(codec PUBLIC oris_importer_core oris_gltf PRIVATE oris_runtime_internal)
# retarget: deformation transfer, the clip retarget, the lip-sync deformer, overrides baked into a clip.
oris_importer_subsystem(retarget PUBLIC oris_importer_solve oris_importer_rig oris_gltf oris_runtime)

# oris_importer: every subsystem, for the command line, the tests and the benchmarks.
add_library(oris_importer INTERFACE)
target_link_libraries(oris_importer INTERFACE oris_importer_core oris_importer_formats oris_importer_footage
                      oris_importer_calibrate oris_importer_rig
                      oris_importer_solve oris_importer_codec oris_importer_retarget)

# The renderer (render/): three parts, each a folder with its headers (oris/render/*.h) and sources.
# oris_render_camera (render/camera): the pinhole camera math as OpenGL wants it, no GL, for programs that
# bring their own GL context (samples/viewer's Solver QA view).
add_library(oris_render_camera STATIC render/camera/src/camera.cpp)
target_include_directories(oris_render_camera PUBLIC render/camera/include)
target_link_libraries(oris_render_camera PUBLIC oris_importer_core)

# oris_render_gl (render/gl): GL calls against whichever GL library the program links (none here):
# GpuMorphPipeline, GLSL programs, images, PNG, clip views. oris_render runs it on OSMesa, samples/viewer
# on a GLFW window's libGL as well.
file(GLOB ORIS_RENDER_GL_SOURCES CONFIGURE_DEPENDS render/gl/src/*.cpp)
add_library(oris_render_gl STATIC ${ORIS_RENDER_GL_SOURCES})
target_include_directories(oris_render_gl PUBLIC render/gl/include PRIVATE ${STB_INCLUDE_DIR})
target_link_libraries(oris_render_gl PUBLIC oris_render_camera oris_runtime)

# oris_render (render/offscreen): headless OpenGL through OSMesa (no window, no display): shaded
# pictures, label and depth buffers, overlays, visibility, the runtime's GPU path on the offscreen context.
file(GLOB ORIS_RENDER_SOURCES CONFIGURE_DEPENDS render/offscreen/src/*.cpp)
add_library(oris_render STATIC ${ORIS_RENDER_SOURCES})
target_include_directories(oris_render PUBLIC render/offscreen/include PRIVATE ${OSMESA_INCLUDE_DIR} ${STB_INCLUDE_DIR})
target_link_libraries(oris_render PUBLIC oris_render_gl oris_runtime PRIVATE ${OSMESA_LIBRARY})

# oris_synth: synthetic captures with ground truth, rendered through virtual helmet cameras.
file(GLOB ORIS_SYNTH_SOURCES CONFIGURE_DEPENDS synth/src/*.cpp)
add_library(oris_synth STATIC ${ORIS_SYNTH_SOURCES})
target_include_directories(oris_synth PUBLIC synth/include)
target_link_libraries(oris_synth PUBLIC oris_importer_rig oris_importer_footage oris_importer_calibrate oris_render PRIVATE opencv_imgproc)

# oris: the command line (spec/cli.md).
add_library(oris_cli_args STATIC cli/arg_parser.cpp)
target_include_directories(oris_cli_args PUBLIC cli)
# oris_cli_files: what a command reads and writes, checked before work and committed together
# (cli/command_files.h); shared by `oris` and `oris-viewer`.
add_library(oris_cli_files STATIC cli/command_files.cpp)
target_include_directories(oris_cli_files PUBLIC cli)
target_link_libraries(oris_cli_files PUBLIC oris_cli_args oris_importer_core)
file(GLOB ORIS_CLI_SOURCES CONFIGURE_DEPENDS cli/*.cpp)
list(REMOVE_ITEM ORIS_CLI_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/cli/arg_parser.cpp
     ${CMAKE_CURRENT_SOURCE_DIR}/cli/command_files.cpp)
add_executable(oris ${ORIS_CLI_SOURCES})
target_link_libraries(oris PRIVATE opencv_calib3d opencv_imgproc oris_cli_args oris_cli_files oris_importer oris_render oris_synth oris_gltf
                      oris_runtime_gltf nlohmann_json::nlohmann_json)
target_compile_definitions(oris PRIVATE ORIS_VERSION="${PROJECT_VERSION}")
