cmake_minimum_required(VERSION 3.22)
project(mgdriver VERSION 0.1.0 LANGUAGES CXX
        DESCRIPTION "Single-point driver for the Mie-Gruneisen elastic-plastic material (NairnMPM MGEOSMaterial)")

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

# Warnings are errors in CI (CI=true in the environment) or on request.
set(_mgd_werror_default OFF)
if(DEFINED ENV{CI})
  set(_mgd_werror_default ON)
endif()
option(MGD_WERROR "Treat compiler warnings as errors" ${_mgd_werror_default})
option(MGD_BUILD_TESTS "Build the GoogleTest suite" ON)
# The Python module (python/, pybind11): on by default, off in sanitizer builds (an ASan-instrumented
# extension cannot load into an uninstrumented interpreter).
if(CMAKE_CXX_FLAGS MATCHES "-fsanitize")
  set(_mgd_python_default OFF)
else()
  set(_mgd_python_default ON)
endif()
option(MGD_PYTHON "Build the Python module mgdriver (needs python3-dev, pybind11-dev; tests: python3-pytest, python3-numpy)" ${_mgd_python_default})
option(MGD_MPI "Build mgdriver sweep with MPI (members split over ranks; OpenMPI from Debian)" OFF)

include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(SUNDIALS REQUIRED COMPONENTS cvodes arkode nvecserial)
find_package(CLI11 REQUIRED)
find_package(Threads REQUIRED)

set(MGD_WARNINGS -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion)
if(MGD_WERROR)
  list(APPEND MGD_WARNINGS -Werror)
endif()

# ---------------------------------------------------------------- the library, by layer
# README "Layout": core (physics, paths, integrators) < io (parsers, CSV, compare, plot, JSON) < run
# (runScene, the physics plan, the error estimate, the provenance) < apps (check, bench, sweep, hugoniot,
# verify, beside the CLI).  Each layer is an object library; ctest `layers` (tests/layers/check_layers.py)
# fails if a file includes a layer above its own, and `layers.core_links_alone` links the core's objects
# without the other layers, so a core that calls into io does not link.  The installed library
# (mgdriver::mgd, libmgdriver.a) holds all four; tests/CMakeLists.txt compiles core, io and run again
# with the test law (mgd_testlaw).
# The elasticity kinds' sources are found, not listed: a new kind is its header (and a source file of its own
# if it has one) plus its line in the Elasticity variant (README "Writing a material").
file(GLOB MGD_ELASTICITY_SOURCES RELATIVE ${PROJECT_SOURCE_DIR} CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/src/elasticity/*.cpp)
set(MGD_CORE_SOURCES
  src/diagnostics.cpp
  src/eos/mie_gruneisen.cpp
  src/hardening/hardening.cpp
  src/hardening/steinberg.cpp
  ${MGD_ELASTICITY_SOURCES}
  src/material/material.cpp
  src/material/mgeos.cpp
  src/path/path.cpp
  src/thermo/thermal.cpp
  src/integrate/event_log.cpp
  src/integrate/incremental.cpp
  src/integrate/path_constraints.cpp
  src/integrate/mixed_control.cpp
  src/integrate/shock.cpp
  src/integrate/ode_system.cpp
  src/integrate/sundials.cpp
  src/integrate/sensitivity.cpp
  src/integrate/path_driver.cpp
)
set(MGD_IO_SOURCES
  src/io/lexer.cpp
  src/io/material_parser.cpp
  src/io/path_parser.cpp
  src/io/csv.cpp
  src/io/compare.cpp
  src/io/json.cpp
  src/io/plot.cpp
)
set(MGD_RUN_SOURCES
  src/run/driver.cpp
  src/run/physics_plan.cpp
  src/run/error_estimate.cpp
  src/run/provenance.cpp
)
set(MGD_APPS_SOURCES
  src/check.cpp
  src/bench.cpp
  src/sweep.cpp
  src/hugoniot.cpp
  src/verify.cpp
)
foreach(layer core io run apps)
  string(TOUPPER ${layer} LAYER)
  list(TRANSFORM MGD_${LAYER}_SOURCES PREPEND ${PROJECT_SOURCE_DIR}/)
  add_library(mgd_${layer} OBJECT ${MGD_${LAYER}_SOURCES})
  target_include_directories(mgd_${layer} PUBLIC ${PROJECT_SOURCE_DIR}/include)
  target_link_libraries(mgd_${layer} PRIVATE Eigen3::Eigen Threads::Threads SUNDIALS::cvodes SUNDIALS::arkode
                        SUNDIALS::nvecserial)
  target_compile_options(mgd_${layer} PRIVATE ${MGD_WARNINGS})
  set_target_properties(mgd_${layer} PROPERTIES POSITION_INDEPENDENT_CODE ON)
endforeach()
target_compile_definitions(mgd_run PRIVATE MGD_VERSION="${PROJECT_VERSION}")
add_library(mgd $<TARGET_OBJECTS:mgd_core> $<TARGET_OBJECTS:mgd_io> $<TARGET_OBJECTS:mgd_run> $<TARGET_OBJECTS:mgd_apps>)
add_library(mgdriver::mgd ALIAS mgd)
target_include_directories(mgd PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(mgd PUBLIC Eigen3::Eigen Threads::Threads PRIVATE SUNDIALS::cvodes SUNDIALS::arkode SUNDIALS::nvecserial)
set_target_properties(mgd PROPERTIES POSITION_INDEPENDENT_CODE ON OUTPUT_NAME mgdriver)

# ---------------------------------------------------------------- calibration (mgdriver fit, issue 13)
# A library of its own so that only the fit links Ceres Solver (Debian libceres-dev).
find_package(Ceres REQUIRED)
add_library(mgd_fit STATIC src/fit.cpp)
target_link_libraries(mgd_fit PUBLIC mgd PRIVATE Ceres::ceres)
target_compile_options(mgd_fit PRIVATE ${MGD_WARNINGS})

# ---------------------------------------------------------------- the thin executable
add_executable(mgdriver src/cli/main.cpp)
target_link_libraries(mgdriver PRIVATE mgd mgd_fit CLI11::CLI11)
if(MGD_MPI)
  find_package(MPI REQUIRED COMPONENTS CXX)
  target_link_libraries(mgdriver PRIVATE MPI::MPI_CXX)
  target_compile_definitions(mgdriver PRIVATE MGD_WITH_MPI)
endif()
target_compile_options(mgdriver PRIVATE ${MGD_WARNINGS})
target_compile_definitions(mgdriver PRIVATE MGD_VERSION="${PROJECT_VERSION}" MGD_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# ---------------------------------------------------------------- install + package config
install(TARGETS mgd EXPORT mgdriverTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(TARGETS mgdriver RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY include/mgd DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(EXPORT mgdriverTargets NAMESPACE mgdriver::
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/mgdriver)
configure_package_config_file(cmake/mgdriverConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/mgdriverConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/mgdriver)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/mgdriverConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/mgdriverConfig.cmake
              ${CMAKE_CURRENT_BINARY_DIR}/mgdriverConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/mgdriver)

# ---------------------------------------------------------------- tests
if(MGD_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()

# ---------------------------------------------------------------- the Python module
if(MGD_PYTHON)
  add_subdirectory(python)
endif()
