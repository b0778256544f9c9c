# oris_importer: the offline importer (Eigen). Formats, rigs, annotation, synthesis, the solver.
file(GLOB ORIS_IMPORTER_SOURCES CONFIGURE_DEPENDS src/*.cpp)
add_library(oris_importer STATIC ${ORIS_IMPORTER_SOURCES})
target_include_directories(oris_importer PUBLIC include)
# oris_runtime_internal (private): the corrective encoder writes its streams with the runtime's writer.
target_link_libraries(oris_importer PUBLIC Eigen3::Eigen oris_runtime oris_gltf PRIVATE oris_runtime_internal
                      nlohmann_json::nlohmann_json)

# oris_render_camera: the pinhole camera math of oris_render (oris/render/camera.h), no GL, for programs
# that bring their own GL context (samples/viewer's Solver QA view).
add_library(oris_render_camera STATIC render/src/camera.cpp)
target_include_directories(oris_render_camera PUBLIC render/include)
target_link_libraries(oris_render_camera PUBLIC Eigen3::Eigen PRIVATE oris_importer)

# oris_render_gl: the renderer's GL-only part (GpuMorphPipeline, images, clip views), GL calls against
# whichever GL library the program links (none here): oris_render runs it on OSMesa, samples/viewer on
# a GLFW window's libGL as well.
add_library(oris_render_gl STATIC render/gl_src/gpu_morph_pipeline.cpp render/gl_src/gl_program.cpp render/src/image.cpp render/src/clip_views.cpp
            render/src/png.cpp)
target_include_directories(oris_render_gl PUBLIC render/include PRIVATE ${STB_INCLUDE_DIR})
target_link_libraries(oris_render_gl PUBLIC oris_render_camera oris_runtime PRIVATE oris_importer)

# oris_render: headless OpenGL rendering through OSMesa (no window, no display).
file(GLOB ORIS_RENDER_SOURCES CONFIGURE_DEPENDS render/src/*.cpp)
list(REMOVE_ITEM ORIS_RENDER_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/render/src/camera.cpp
     ${CMAKE_CURRENT_SOURCE_DIR}/render/src/image.cpp ${CMAKE_CURRENT_SOURCE_DIR}/render/src/clip_views.cpp
     ${CMAKE_CURRENT_SOURCE_DIR}/render/src/png.cpp)
add_library(oris_render STATIC ${ORIS_RENDER_SOURCES})
target_link_libraries(oris_render PUBLIC oris_render_camera oris_render_gl)
target_include_directories(oris_render PUBLIC render/include PRIVATE ${OSMESA_INCLUDE_DIR} ${STB_INCLUDE_DIR})
target_link_libraries(oris_render PUBLIC Eigen3::Eigen PRIVATE oris_importer ${OSMESA_LIBRARY})
target_link_libraries(oris_render PUBLIC oris_runtime)  # gpu_morph_renderer.h: the runtime's GPU layout

# oris: the command line (spec/cli.md).
add_library(oris_cli_args STATIC cli/arg_parser.cpp)
target_include_directories(oris_cli_args PUBLIC cli)
# oris_cli_files: what a command reads and writes, checked before work and committed together
# (cli/command_files.h); shared by `oris` and `oris-viewer`.
add_library(oris_cli_files STATIC cli/command_files.cpp)
target_include_directories(oris_cli_files PUBLIC cli)
target_link_libraries(oris_cli_files PUBLIC oris_cli_args oris_importer)
file(GLOB ORIS_CLI_SOURCES CONFIGURE_DEPENDS cli/*.cpp)
list(REMOVE_ITEM ORIS_CLI_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/cli/arg_parser.cpp
     ${CMAKE_CURRENT_SOURCE_DIR}/cli/command_files.cpp)
add_executable(oris ${ORIS_CLI_SOURCES})
target_link_libraries(oris PRIVATE oris_cli_args oris_cli_files oris_importer oris_render oris_gltf oris_runtime_gltf nlohmann_json::nlohmann_json)
target_compile_definitions(oris PRIVATE ORIS_VERSION="${PROJECT_VERSION}")

# oris_synth: synthetic captures with ground truth, rendered through virtual helmet cameras.
file(GLOB ORIS_SYNTH_SOURCES CONFIGURE_DEPENDS synth/src/*.cpp)
add_library(oris_synth STATIC ${ORIS_SYNTH_SOURCES})
target_include_directories(oris_synth PUBLIC synth/include)
target_link_libraries(oris_synth PUBLIC oris_importer oris_render)
target_link_libraries(oris PRIVATE oris_synth)
