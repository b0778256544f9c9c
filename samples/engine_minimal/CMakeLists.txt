# engine_minimal: the smallest engine-side use of oris, a C99 program built against the installed
# package (cmake -S samples/engine_minimal -B B -DCMAKE_PREFIX_PATH=<oris install prefix>).
cmake_minimum_required(VERSION 3.25)
project(engine_minimal LANGUAGES C)

find_package(oris 0.1 CONFIG REQUIRED)

add_executable(engine_minimal main.c)
target_link_libraries(engine_minimal PRIVATE oris::oris)
set_target_properties(engine_minimal PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF)
target_compile_options(engine_minimal PRIVATE -Wall -Wextra -pedantic -Werror)
