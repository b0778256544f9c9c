# The C API's tests: oris/oris.h compiled as C99 (-pedantic -Werror) into a translation unit that
# oris_unit_tests links (c_api_test.cpp calls it), and oris_unit_tests linking oris_c. Without the
# clip loader (runtime/loader/src) there is no oris_c: c_api_test.cpp is then left out.
if(TARGET oris_c)
  add_library(oris_c_header_c99 OBJECT ${PROJECT_SOURCE_DIR}/tests/unit/c_api_header_c99.c)
  target_include_directories(oris_c_header_c99 PRIVATE ${PROJECT_SOURCE_DIR}/sdk/include)
  set_target_properties(oris_c_header_c99 PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF)
  target_compile_options(oris_c_header_c99 PRIVATE -pedantic -Werror)
  target_sources(oris_unit_tests PRIVATE $<TARGET_OBJECTS:oris_c_header_c99>)
  target_link_libraries(oris_unit_tests PRIVATE oris_c oris_runtime_gltf)
else()
  set_source_files_properties(${PROJECT_SOURCE_DIR}/tests/unit/c_api_test.cpp PROPERTIES HEADER_FILE_ONLY ON)
endif()
