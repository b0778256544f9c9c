# The render-farm tests (docs/farm.md): tools/oris-slurm-submit on a real single-node Slurm cluster that
# tests/farm/slurm_ict_facecap.sh starts on loopback (slurm-wlm + munge, scripts/install-deps.sh).
#   farm.ict_facecap_capture  the ict-facecap capture (oris synth of the facecap performance on the ICT
#                             rig) into <build>/data/farm/ict-facecap, kept while its inputs hash the same
#   farm.slurm_ict_facecap    the shot in chunks of 50 on the cluster, merged, compared with a whole run
#   farm.submit_usage         the script's options, errors and chunking, without a cluster or data
# The first two say SKIPPED and pass without the data, and fail instead when ORIS_REQUIRE_DATA=1.
add_executable(oris_farm_compare ${CMAKE_CURRENT_SOURCE_DIR}/farm/farm_compare_main.cpp)
target_link_libraries(oris_farm_compare PRIVATE oris_importer oris_gltf)

add_test(NAME farm.ict_facecap_capture
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/farm/make_ict_facecap_capture.sh $<TARGET_FILE:oris>
                 ${CMAKE_BINARY_DIR}/data/ict/ict.rig.json ${CMAKE_BINARY_DIR}/data/farm/ict-facecap)
set_tests_properties(farm.ict_facecap_capture PROPERTIES FIXTURES_REQUIRED ict_annotated
                     FIXTURES_SETUP farm_ict_facecap SKIP_REGULAR_EXPRESSION "SKIPPED:"
                     ENVIRONMENT "${ORIS_TEST_ENV}" TIMEOUT 900)

add_test(NAME farm.slurm_ict_facecap
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/farm/slurm_ict_facecap.sh $<TARGET_FILE:oris>
                 $<TARGET_FILE:oris_farm_compare> ${CMAKE_BINARY_DIR}/data/ict/ict.rig.json
                 ${CMAKE_BINARY_DIR}/data/farm/ict-facecap/capture.json)
set_tests_properties(farm.slurm_ict_facecap PROPERTIES FIXTURES_REQUIRED "ict_annotated;farm_ict_facecap"
                     SKIP_REGULAR_EXPRESSION "SKIPPED:" ENVIRONMENT "${ORIS_TEST_ENV}" TIMEOUT 900)

# farm.submit_usage: the script's options, errors and chunking (--dry-run); no cluster, no data.
add_test(NAME farm.submit_usage COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/farm/submit_usage_test.sh $<TARGET_FILE:oris>)
