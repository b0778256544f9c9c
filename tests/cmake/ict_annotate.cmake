# data.ict_annotate: the ICT rig description, written by the `oris` command itself:
#   oris rig annotate <build>/data/ict/ict.glb --preset ict --out <build>/data/ict/ict.rig.json
# ict.glb comes from the data.ict_rig fixture; the data tests and benchmarks read ict.rig.json.
add_test(NAME data.ict_annotate
         COMMAND ${CMAKE_COMMAND} -DORIS_EXE=$<TARGET_FILE:oris> -DRIG=${CMAKE_BINARY_DIR}/data/ict/ict.glb
                 -DOUT=${CMAKE_BINARY_DIR}/data/ict/ict.rig.json -P ${CMAKE_CURRENT_LIST_DIR}/run_ict_annotate.cmake)
set_tests_properties(data.ict_annotate PROPERTIES FIXTURES_REQUIRED ict_rig FIXTURES_SETUP ict_annotated SKIP_REGULAR_EXPRESSION "SKIPPED:"
                     ENVIRONMENT "${ORIS_TEST_ENV}")
