# Writes the ICT rig description with `oris rig annotate RIG --preset ict --out OUT`.
# Runs as a CTest fixture: cmake -DORIS_EXE=... -DRIG=.../ict.glb -DOUT=.../ict.rig.json -P ict_annotate.cmake
# Without RIG (no shared data, so data.ict_rig made nothing) it says SKIPPED and succeeds, unless
# ORIS_REQUIRE_DATA=1, where it fails.
foreach(var ORIS_EXE RIG OUT)
  if(NOT DEFINED ${var})
    message(FATAL_ERROR "ict_annotate.cmake: -D${var}=... is required")
  endif()
endforeach()
if(NOT EXISTS "${RIG}")
  if("$ENV{ORIS_REQUIRE_DATA}" STREQUAL "1")
    message(FATAL_ERROR "ORIS_REQUIRE_DATA=1 but ${RIG} is missing (the data.ict_rig fixture makes it; set ORIS_DATA_DIR)")
  endif()
  message(STATUS "SKIPPED: ${RIG} not found; no ICT rig description written (set ORIS_DATA_DIR)")
  return()
endif()
execute_process(COMMAND "${ORIS_EXE}" rig annotate "${RIG}" --preset ict --out "${OUT}"
                RESULT_VARIABLE status OUTPUT_VARIABLE output ERROR_VARIABLE errors)
if(NOT status EQUAL 0)
  message(FATAL_ERROR "oris rig annotate ${RIG} --preset ict failed (exit ${status}):\n${output}${errors}")
endif()
if(NOT EXISTS "${OUT}")
  message(FATAL_ERROR "oris rig annotate exited 0 but wrote no ${OUT}")
endif()
string(STRIP "${output}" output)
message(STATUS "${output}")
