# Builds the ICT-FaceKit glTF rig with the `oris` command itself:
#   oris rig from-obj ICT_DIR/FaceXModel --neutral generic_neutral_mesh.obj --out OUT --unit-m 0.01
#        --shapes <the 53 names of FaceXModel/vertex_indices.json "expressions", in that order>
# Runs as a CTest fixture: cmake -DORIS=... -DICT_DIR=<build>/data/ict-facekit -DOUT=<build>/data/ict/ict.glb -P make_ict_rig.cmake
# Without the unpacked data it says SKIPPED and succeeds, unless ORIS_REQUIRE_DATA=1, where it fails.
# An existing OUT newer than every OBJ and than the oris executable is kept.
set(model "${ICT_DIR}/FaceXModel")
set(neutral "${model}/generic_neutral_mesh.obj")
set(index_json "${model}/vertex_indices.json")
if(NOT EXISTS "${neutral}" OR NOT EXISTS "${index_json}")
  if("$ENV{ORIS_REQUIRE_DATA}" STREQUAL "1")
    message(FATAL_ERROR "ORIS_REQUIRE_DATA=1 but the unpacked ICT-FaceKit (${neutral}) is missing")
  endif()
  message(STATUS "SKIPPED: unpacked ICT-FaceKit not found at ${model}; the ICT rig is not built")
  return()
endif()

file(READ "${index_json}" indices)
string(JSON count LENGTH "${indices}" expressions)
if(count LESS 1)
  message(FATAL_ERROR "${index_json}: expressions: expected a list of shape names")
endif()
math(EXPR last "${count} - 1")
set(shapes "")
set(inputs "${neutral}" "${ORIS}")
foreach(i RANGE ${last})
  string(JSON name GET "${indices}" expressions ${i})
  list(APPEND shapes "${name}")
  list(APPEND inputs "${model}/${name}.obj")
endforeach()

if(EXISTS "${OUT}")
  set(up_to_date TRUE)
  foreach(input ${inputs})
    # IS_NEWER_THAN is true when OUT is newer than (or as new as) the input, or when one is missing.
    if(NOT EXISTS "${input}" OR NOT "${OUT}" IS_NEWER_THAN "${input}")
      set(up_to_date FALSE)
    endif()
  endforeach()
  if(up_to_date)
    message(STATUS "ICT rig ${OUT} is up to date (${count} shapes)")
    return()
  endif()
endif()

string(REPLACE ";" "," shape_list "${shapes}")
get_filename_component(out_dir "${OUT}" DIRECTORY)
file(MAKE_DIRECTORY "${out_dir}")
execute_process(COMMAND "${ORIS}" rig from-obj "${model}" --neutral generic_neutral_mesh.obj --out "${OUT}"
                        --unit-m 0.01 --shapes "${shape_list}"
                RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "oris rig from-obj failed (exit ${rc})")
endif()
message(STATUS "ICT rig written to ${OUT} (${count} shapes)")
