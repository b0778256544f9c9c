# data.ict_rig: the ICT-FaceKit glTF rig, <build>/data/ict/ict.glb, built by `oris rig from-obj` from the
# unpacked OBJs (fixture ict_rig, needs ict_unpacked). Says SKIPPED and passes without the data.
add_test(NAME data.ict_rig
         COMMAND ${CMAKE_COMMAND} -DORIS=$<TARGET_FILE:oris> -DICT_DIR=${CMAKE_BINARY_DIR}/data/ict-facekit
                 -DOUT=${CMAKE_BINARY_DIR}/data/ict/ict.glb -P ${CMAKE_CURRENT_LIST_DIR}/run_make_ict_rig.cmake)
set_tests_properties(data.ict_rig PROPERTIES FIXTURES_REQUIRED ict_unpacked FIXTURES_SETUP ict_rig
                     ENVIRONMENT "${ORIS_TEST_ENV}")
