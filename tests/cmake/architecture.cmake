# architecture.include_arrows: every #include in the importer's folders reaches only the folders its own
# row of docs/architecture.md ("Who may use whom") lists; a folder missing from the table fails too.
add_test(NAME architecture.include_arrows
         COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -P ${CMAKE_CURRENT_LIST_DIR}/run_include_arrows.cmake)
# ... and the check itself refuses a reach and an unlisted folder (a tree made for it in the build dir).
add_test(NAME architecture.include_arrows_refuses_a_reach
         COMMAND ${CMAKE_COMMAND} -DFIXTURE_DIR=${CMAKE_CURRENT_BINARY_DIR}/include_arrows_fixture
                 -DCHECK=${CMAKE_CURRENT_LIST_DIR}/run_include_arrows.cmake
                 -P ${CMAKE_CURRENT_LIST_DIR}/run_include_arrows_fixture.cmake)
