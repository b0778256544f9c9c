# Runs run_include_arrows.cmake (CHECK) on small trees under FIXTURE_DIR: one that keeps the arrows
# (must pass), one where core includes a solve header and one with a folder the table does not list
# (each must fail, naming the file or the folder). architecture.cmake registers it.
cmake_minimum_required(VERSION 3.25)

function(make_tree dir core_include extra_folder)
  file(REMOVE_RECURSE ${dir})
  file(WRITE ${dir}/docs/architecture.md "<!-- include-arrows -->
| folder | may include |
|---|---|
| `importer/core` | (nothing) |
| `importer/solve` | `importer/core` |
<!-- /include-arrows -->
")
  file(WRITE ${dir}/importer/core/include/oris/importer/core/a.h "#pragma once\n")
  file(WRITE ${dir}/importer/core/src/a.cpp "#include \"oris/importer/core/a.h\"\n${core_include}\n")
  file(WRITE ${dir}/importer/solve/include/oris/importer/solve/b.h "#pragma once\n#include \"oris/importer/core/a.h\"\n")
  file(WRITE ${dir}/importer/solve/src/b.cpp "#include \"oris/importer/solve/b.h\"\n#include <vector>\n")
  if(extra_folder)
    file(WRITE ${dir}/importer/${extra_folder}/src/c.cpp "#include \"oris/importer/solve/b.h\"\n")
  endif()
endfunction()

function(run_check dir out_result out_text)
  execute_process(COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${dir} -DMIN_FILES=2 -P ${CHECK}
                  RESULT_VARIABLE result OUTPUT_VARIABLE out ERROR_VARIABLE err)
  set(${out_result} ${result} PARENT_SCOPE)
  set(${out_text} "${out}${err}" PARENT_SCOPE)
endfunction()

make_tree(${FIXTURE_DIR}/clean "" "")
run_check(${FIXTURE_DIR}/clean result text)
if(NOT result EQUAL 0)
  message(FATAL_ERROR "a tree that keeps the arrows was refused:\n${text}")
endif()

make_tree(${FIXTURE_DIR}/reach "#include \"oris/importer/solve/b.h\"" "")
run_check(${FIXTURE_DIR}/reach result text)
if(result EQUAL 0 OR NOT text MATCHES "importer/core/src/a.cpp: includes oris/importer/solve/b.h \\(importer/solve\\), which importer/core may not use")
  message(FATAL_ERROR "core including a solve header was not refused (exit ${result}):\n${text}")
endif()

make_tree(${FIXTURE_DIR}/unlisted "" "track")
run_check(${FIXTURE_DIR}/unlisted result text)
if(result EQUAL 0 OR NOT text MATCHES "importer/track: a folder that docs/architecture.md's include-arrows table does not list")
  message(FATAL_ERROR "a folder missing from the table was not refused (exit ${result}):\n${text}")
endif()
message(STATUS "include arrows: a clean tree passes; a reach past the arrows and an unlisted folder fail")
