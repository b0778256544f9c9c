# Sample applications. The viewer arrives with issue 8.

# The viewer's Solver QA view (issue 8): a library of its own, so the tests build it without GLFW.
include(${CMAKE_CURRENT_SOURCE_DIR}/viewer/qa.cmake)

# oris-viewer (issue 8): GLFW + OpenGL 3.3 + Dear ImGui, with an OSMesa build for --screenshot.
add_subdirectory(viewer)
