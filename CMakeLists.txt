cmake_minimum_required(VERSION 3.25)
project(oris VERSION 0.1.0 DESCRIPTION "Facial performance capture to game-ready animation" LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(ORIS_WERROR "Treat compiler warnings as errors (CI)" OFF)
option(ORIS_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(ORIS_BUILD_TESTS "Build the unit and data tests" ON)
option(ORIS_BUILD_BENCHMARKS "Build oris_bench (Google Benchmark)" ON)
set(ORIS_DATA_DIR "${CMAKE_SOURCE_DIR}/../shared/data" CACHE PATH "Shared data (ICT-FaceKit, facecap); tests read ORIS_DATA_DIR from the environment first")

add_compile_options(-Wall -Wextra)
# GCC 12 reports false -Wrestrict positives on "literal" + std::string at -O2 (GCC bug 105651).
add_compile_options($<$<CXX_COMPILER_ID:GNU>:-Wno-restrict>)
if(ORIS_WERROR)
  add_compile_options(-Werror)
endif()
if(ORIS_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
  # GCC 12 with the sanitizers at -O1 reports false -Wmaybe-uninitialized positives inside libstdc++
  # (std::function in <regex>'s NFA); the release build (-O3, ORIS_WERROR in CI) still checks it.
  add_compile_options($<$<CXX_COMPILER_ID:GNU>:-Wno-maybe-uninitialized>)
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(TinyGLTF REQUIRED)
find_package(PNG REQUIRED)
find_path(OSMESA_INCLUDE_DIR GL/osmesa.h REQUIRED)
find_library(OSMESA_LIBRARY OSMesa REQUIRED)
find_path(STB_INCLUDE_DIR stb_image_write.h PATH_SUFFIXES stb REQUIRED)
# OpenCV (importer side only: calibration (aruco: ChArUco boards), images, and the tests that hold the lens
# to OpenCV's model).
find_package(OpenCV 4.5 REQUIRED COMPONENTS core calib3d imgproc imgcodecs videoio aruco)

add_subdirectory(runtime)
add_subdirectory(importer)
add_subdirectory(samples)

if(ORIS_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(ORIS_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()
