# The viewer's Solver QA view (samples/viewer/qa.cmake): its tests in oris_unit_tests (procedural rig)
# and oris_data_tests (ICT-FaceKit), drawn on the OSMesa context that oris_render brings. Without the
# view's target (no GL headers) they are left out.
if(TARGET oris_viewer_qa)
  target_link_libraries(oris_unit_tests PRIVATE oris_viewer_qa)
  if(TARGET oris_data_tests)
    target_link_libraries(oris_data_tests PRIVATE oris_viewer_qa)
  endif()
else()
  set_source_files_properties(${PROJECT_SOURCE_DIR}/tests/unit/capture_qa_view_test.cpp
                              ${PROJECT_SOURCE_DIR}/tests/data/capture_qa_view_ict_test.cpp PROPERTIES HEADER_FILE_ONLY ON)
endif()
