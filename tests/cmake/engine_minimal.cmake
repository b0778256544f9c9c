# sdk.engine_minimal: `cmake --install` of this build into a temp prefix, samples/engine_minimal (C99)
# configured and built against it with find_package(oris), run on a clip `oris solve` makes from a
# procedural shot; its baked frame must equal `oris bake`'s (PC2) to 1e-6 m (run_engine_minimal.cmake).
if(TARGET oris_c)
  add_executable(oris_obj_vs_pc2 ${PROJECT_SOURCE_DIR}/tests/support/obj_vs_pc2_main.cpp)
  target_link_libraries(oris_obj_vs_pc2 PRIVATE oris_importer)
  add_test(NAME sdk.engine_minimal
           COMMAND ${CMAKE_COMMAND} -DORIS=$<TARGET_FILE:oris> -DCOMPARE=$<TARGET_FILE:oris_obj_vs_pc2>
                   -DBUILD_DIR=${CMAKE_BINARY_DIR} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
                   -DWORK_DIR=${CMAKE_BINARY_DIR}/tests/engine_minimal -DC_COMPILER=${CMAKE_C_COMPILER}
                   -P ${CMAKE_CURRENT_LIST_DIR}/run_engine_minimal.cmake)
  set_tests_properties(sdk.engine_minimal PROPERTIES TIMEOUT 600)
endif()
