# Sample applications.

# The viewer's Solver QA view: a library of its own, so the tests build it without GLFW.
include(${CMAKE_CURRENT_SOURCE_DIR}/viewer/qa.cmake)

# oris-viewer: GLFW + OpenGL 3.3 + Dear ImGui, with an OSMesa build for --screenshot.
add_subdirectory(viewer)
