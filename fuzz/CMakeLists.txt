# libFuzzer targets for mgdriver's input readers (issue "Robustness", item 4).
#
#   cmake -S fuzz -B build-fuzz -DCMAKE_CXX_COMPILER=clang++ && cmake --build build-fuzz -j2
#   ./build-fuzz/fuzz_path fuzz/corpus/fuzz_path -max_total_time=60
#
# A standalone project (not added to the main build): it needs clang with its fuzzer runtime
# (Debian: clang, libclang-rt-14-dev) and compiles the library sources the readers use, instrumented
# with ASan + UBSan + libFuzzer coverage.  .ci/fuzz.sh builds and runs it.
cmake_minimum_required(VERSION 3.22)
project(mgdriver_fuzz LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  # The flags below set the optimisation level; no build type adds its own -O/-DNDEBUG.
  set(CMAKE_BUILD_TYPE "" CACHE STRING "Build type (flags are set by this project)" FORCE)
endif()

if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "the fuzz targets need clang's libFuzzer: configure with -DCMAKE_CXX_COMPILER=clang++ "
                      "(found ${CMAKE_CXX_COMPILER_ID} ${CMAKE_CXX_COMPILER})")
endif()

find_package(Eigen3 3.3 REQUIRED NO_MODULE)

get_filename_component(MGD_ROOT "${CMAKE_CURRENT_SOURCE_DIR}/.." ABSOLUTE)

# The sources the three readers reach (lexer, material and path parsers with the scene checks, CSV
# reader and comparison) and what those reference: no integrators, so no SUNDIALS.
set(MGD_FUZZ_LIBRARY_SOURCES
  ${MGD_ROOT}/src/diagnostics.cpp
  ${MGD_ROOT}/src/io/lexer.cpp
  ${MGD_ROOT}/src/io/material_parser.cpp
  ${MGD_ROOT}/src/io/path_parser.cpp
  ${MGD_ROOT}/src/io/csv.cpp
  ${MGD_ROOT}/src/io/compare.cpp
  ${MGD_ROOT}/src/io/json.cpp
  ${MGD_ROOT}/src/path/path.cpp
  ${MGD_ROOT}/src/thermo/thermal.cpp
  ${MGD_ROOT}/src/hardening/hardening.cpp
  ${MGD_ROOT}/src/hardening/steinberg.cpp
  ${MGD_ROOT}/src/material/material.cpp
  ${MGD_ROOT}/src/eos/mie_gruneisen.cpp
)
# The elasticity kinds (the material types come from their variant), found as the main build finds them.
file(GLOB MGD_FUZZ_ELASTICITY_SOURCES CONFIGURE_DEPENDS ${MGD_ROOT}/src/elasticity/*.cpp)
list(APPEND MGD_FUZZ_LIBRARY_SOURCES ${MGD_FUZZ_ELASTICITY_SOURCES})

set(MGD_FUZZ_SANITIZE address,undefined)
set(MGD_FUZZ_COMMON_FLAGS -g -O1 -fno-omit-frame-pointer -fno-sanitize-recover=all)

# The library: instrumented for coverage and the sanitizers, without libFuzzer's main.
add_library(mgd_fuzz_lib STATIC ${MGD_FUZZ_LIBRARY_SOURCES})
target_include_directories(mgd_fuzz_lib PUBLIC ${MGD_ROOT}/include)
target_link_libraries(mgd_fuzz_lib PUBLIC Eigen3::Eigen)
target_compile_definitions(mgd_fuzz_lib PRIVATE MGD_VERSION="fuzz")
target_compile_options(mgd_fuzz_lib PUBLIC ${MGD_FUZZ_COMMON_FLAGS} -fsanitize=fuzzer-no-link,${MGD_FUZZ_SANITIZE})

foreach(target fuzz_material fuzz_path fuzz_csv)
  add_executable(${target} ${target}.cpp)
  target_link_libraries(${target} PRIVATE mgd_fuzz_lib)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion
                         -fsanitize=fuzzer,${MGD_FUZZ_SANITIZE})
  target_link_options(${target} PRIVATE -fsanitize=fuzzer,${MGD_FUZZ_SANITIZE})
endforeach()
