# Shared-data fixture: unpacks ICT-FaceKit into the build tree (never the source tree), then builds its
# glTF rig and rig description with the `oris` command itself.
add_test(NAME data.unpack_ict
         COMMAND ${CMAKE_COMMAND} -DDATA_DIR=${ORIS_DATA_DIR} -DOUT_DIR=${CMAKE_BINARY_DIR}/data
                 -P ${CMAKE_CURRENT_LIST_DIR}/run_unpack_ict.cmake)
set_tests_properties(data.unpack_ict PROPERTIES FIXTURES_SETUP ict_unpacked SKIP_REGULAR_EXPRESSION "SKIPPED:")
