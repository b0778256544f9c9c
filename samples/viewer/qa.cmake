# oris_viewer_qa: the viewer's Solver QA view (capture_qa_view.h) and its footage backdrop (footage_backdrop.h). OpenGL 3.3 core calls only, no
# context of its own and no GL library linked: the program linking it brings both (libGL through
# GLFW for the window, OSMesa for --screenshot and the tests). Included by samples/CMakeLists.txt
# (or samples/viewer/CMakeLists.txt); the guard makes a second include harmless.
if(NOT TARGET oris_viewer_qa)
  find_path(ORIS_GL_INCLUDE_DIR GL/glext.h)
  if(ORIS_GL_INCLUDE_DIR)
    add_library(oris_viewer_qa STATIC ${CMAKE_CURRENT_LIST_DIR}/capture_qa_frame.cpp
                                      ${CMAKE_CURRENT_LIST_DIR}/capture_qa_view.cpp
                                      ${CMAKE_CURRENT_LIST_DIR}/footage_backdrop.cpp)
    target_include_directories(oris_viewer_qa PUBLIC ${CMAKE_CURRENT_LIST_DIR} PRIVATE ${ORIS_GL_INCLUDE_DIR})
    target_link_libraries(oris_viewer_qa PUBLIC oris_importer_formats oris_importer_footage oris_render_camera oris_render_gl
                          Eigen3::Eigen PRIVATE opencv_imgproc)
  else()
    message(STATUS "oris_viewer_qa: no GL/glext.h, the Solver QA view is not built")
  endif()
endif()
