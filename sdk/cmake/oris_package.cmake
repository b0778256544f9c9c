# The installed CMake package: `cmake --install <build> --prefix P` puts the public headers in
# P/include, the static libraries the C API needs in P/lib, and orisConfig.cmake, orisConfigVersion.cmake
# and orisTargets.cmake in P/lib/cmake/oris, so that `find_package(oris CONFIG REQUIRED)` gives
#   oris::oris          the C API (oris/oris.h), usable from C (the link pulls in the C++ runtime)
#   oris::runtime       the C++ runtime core (oris/runtime/*.h), standard library only
#   oris::runtime_gltf  the C++ clip loader (oris/loader/load_clip.h)
# oris::gltf (the glTF reader the loader links privately) comes along; its own private dependencies,
# TinyGLTF (a shared library) and nlohmann_json (header only), are found by orisConfig.cmake.
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

set(ORIS_PACKAGE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/oris)

set_target_properties(oris_c PROPERTIES EXPORT_NAME oris)
set_target_properties(oris_runtime PROPERTIES EXPORT_NAME runtime)
set_target_properties(oris_runtime_gltf PROPERTIES EXPORT_NAME runtime_gltf)
set_target_properties(oris_gltf PROPERTIES EXPORT_NAME gltf)

# A sanitized build (ORIS_SANITIZE, the debug preset) installs archives compiled with the sanitizers:
# whatever links them (samples/engine_minimal, the sdk.engine_minimal test) needs the same runtimes.
if(ORIS_SANITIZE)
  target_link_options(oris_runtime INTERFACE -fsanitize=address,undefined)
endif()

install(TARGETS oris_c oris_runtime oris_runtime_gltf oris_gltf EXPORT orisTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY ${PROJECT_SOURCE_DIR}/sdk/include/ ${PROJECT_SOURCE_DIR}/runtime/loader/include/
                  ${PROJECT_SOURCE_DIR}/runtime/gltf/include/
        DESTINATION ${CMAKE_INSTALL_INCLUDEDIR} FILES_MATCHING PATTERN "*.h")
install(EXPORT orisTargets NAMESPACE oris:: DESTINATION ${ORIS_PACKAGE_DIR})

# The C++ standard library the C++ compiler links implicitly, for C-only consumers (the C driver of the
# same toolchain finds it).
set(ORIS_CXX_RUNTIME_LIBRARIES ${CMAKE_CXX_IMPLICIT_LINK_LIBRARIES})
list(REMOVE_ITEM ORIS_CXX_RUNTIME_LIBRARIES c gcc gcc_s)  # the C driver adds these itself
configure_package_config_file(${CMAKE_CURRENT_LIST_DIR}/orisConfig.cmake.in
                              ${CMAKE_BINARY_DIR}/package/orisConfig.cmake INSTALL_DESTINATION ${ORIS_PACKAGE_DIR})
write_basic_package_version_file(${CMAKE_BINARY_DIR}/package/orisConfigVersion.cmake VERSION ${PROJECT_VERSION}
                                 COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_BINARY_DIR}/package/orisConfig.cmake ${CMAKE_BINARY_DIR}/package/orisConfigVersion.cmake
        DESTINATION ${ORIS_PACKAGE_DIR})
