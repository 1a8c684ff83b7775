find_package(GTest REQUIRED)
include(GoogleTest)
add_executable(mgd_tests
  unit/test_eos.cpp
  unit/test_hardening.cpp
  unit/test_steinberg.cpp
  unit/test_return_map.cpp
  unit/test_parser.cpp
  unit/test_plot.cpp
  unit/test_compare.cpp
  verification/test_material_point.cpp
  verification/test_incremental_order.cpp
  regression/test_hugoniot.cpp
  regression/test_nairnmpm.cpp
  regression/test_nairnmpm2015.cpp
  unit/test_sweep.cpp
  unit/test_fuzz_regressions.cpp
  verification/test_sundials.cpp
  verification/test_sensitivity.cpp
  verification/test_objectivity.cpp
  verification/test_laws_integrators.cpp
  verification/test_tolerance.cpp
  unit/test_verify.cpp
  unit/test_error_estimate.cpp
  verification/test_features.cpp
  unit/test_check.cpp
  unit/test_everyday.cpp
  unit/test_path_constraints.cpp
)
target_link_libraries(mgd_tests PRIVATE mgd GTest::gtest_main)
target_compile_options(mgd_tests PRIVATE ${MGD_WARNINGS})
target_compile_definitions(mgd_tests PRIVATE MGD_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(mgd_tests DISCOVERY_TIMEOUT 60)

# The test law and the test elasticity kind (issue 18 item 6): tests/unit/test_law.hpp and test_kind.hpp,
# added to the HardeningLaw and Elasticity variants by their one line each under MGD_TEST_LAW.  Only this
# copy of the library (core, io and run, compiled again with MGD_TEST_LAW) has them, so the shipped library
# and CLI do not offer them.  Its tests: the typed checks of every law in
# the variant (values, slopes in every input, capabilities), the typed checks of every elasticity kind
# (test_elasticity.cpp), and the test law and the test kind through every integrator.
add_library(mgd_testlaw STATIC ${MGD_CORE_SOURCES} ${MGD_IO_SOURCES} ${MGD_RUN_SOURCES})
target_include_directories(mgd_testlaw PUBLIC ${PROJECT_SOURCE_DIR}/include ${CMAKE_CURRENT_SOURCE_DIR}/unit)
target_compile_definitions(mgd_testlaw PUBLIC MGD_TEST_LAW PRIVATE MGD_VERSION="${PROJECT_VERSION}")
target_link_libraries(mgd_testlaw PUBLIC Eigen3::Eigen Threads::Threads PRIVATE SUNDIALS::cvodes SUNDIALS::arkode SUNDIALS::nvecserial)
target_compile_options(mgd_testlaw PRIVATE ${MGD_WARNINGS})
add_executable(mgd_testlaw_tests unit/test_law_slopes.cpp verification/test_law_every_integrator.cpp
               unit/test_elasticity.cpp verification/test_kind_every_integrator.cpp)
target_link_libraries(mgd_testlaw_tests PRIVATE mgd_testlaw GTest::gtest_main)
target_compile_options(mgd_testlaw_tests PRIVATE ${MGD_WARNINGS})
target_compile_definitions(mgd_testlaw_tests PRIVATE MGD_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(mgd_testlaw_tests DISCOVERY_TIMEOUT 60)

# The layers (README "Layout"): no file includes a layer above its own, and the core's objects link
# alone (a core that called into io, run or apps would leave undefined symbols).
add_test(NAME layers COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/layers/check_layers.py ${PROJECT_SOURCE_DIR})
add_executable(mgd_core_only layers/core_only.cpp $<TARGET_OBJECTS:mgd_core>)
target_link_libraries(mgd_core_only PRIVATE Eigen3::Eigen Threads::Threads SUNDIALS::cvodes SUNDIALS::arkode
                      SUNDIALS::nvecserial)
target_include_directories(mgd_core_only PRIVATE ${PROJECT_SOURCE_DIR}/include)
target_compile_options(mgd_core_only PRIVATE ${MGD_WARNINGS})
add_test(NAME layers.core_links_alone COMMAND mgd_core_only)
# mgdriver fit (issue 13): synthetic recovery, Marsh copper against a least-squares line, NairnMPM HEAD's
# copper (tests/unit/test_fit.cpp), and its command line, bad input and the README's example
# (tests/cli/test_fit_cli.sh).  Its own executable: only the fit links Ceres.
add_executable(mgd_fit_tests unit/test_fit.cpp)
target_link_libraries(mgd_fit_tests PRIVATE mgd_fit GTest::gtest_main)
target_compile_options(mgd_fit_tests PRIVATE ${MGD_WARNINGS})
target_compile_definitions(mgd_fit_tests PRIVATE MGD_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(mgd_fit_tests DISCOVERY_TIMEOUT 60)
add_test(NAME cli.fit COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_fit_cli.sh $<TARGET_FILE:mgdriver> ${PROJECT_SOURCE_DIR})

# Command-line contract: exit codes, help, atomic outputs.
add_test(NAME cli COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_cli.sh $<TARGET_FILE:mgdriver> ${PROJECT_SOURCE_DIR})

# mgdriver verify (issue #8 item 3) on every shipped scene's default output, and its command line.
file(GLOB MGD_SHIPPED_SCENES RELATIVE ${PROJECT_SOURCE_DIR}/paths CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/paths/*.path)
foreach(path ${MGD_SHIPPED_SCENES})
  string(REGEX REPLACE "\\.path$" "" scene ${path})
  add_test(NAME verify.${scene} COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/verify_scene.sh $<TARGET_FILE:mgdriver>
           ${PROJECT_SOURCE_DIR} ${scene})
endforeach()
# Everyday use (issue 15): the material library checked and run (materials/), Include and
# MGD_MATERIAL_PATH, rates, the friction points, domain warnings, sweeps of shocks, the sweep overlay plot.
add_test(NAME materials.check COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_materials.sh $<TARGET_FILE:mgdriver> ${PROJECT_SOURCE_DIR})
add_test(NAME cli.everyday COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_everyday.sh $<TARGET_FILE:mgdriver> ${PROJECT_SOURCE_DIR})
add_test(NAME cli.verify COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_verify_cli.sh $<TARGET_FILE:mgdriver> ${PROJECT_SOURCE_DIR})
# Reviewers' files that verify once misjudged (tests/verify_cases/README.md), and corrupted copies that must fail.
add_test(NAME verify.cases COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/verify_cases.sh $<TARGET_FILE:mgdriver> ${PROJECT_SOURCE_DIR})
# Review 3 (D1): strains of 1e-5, where U's absolute tolerance was a thousand times U's own size and verify's
# energy check failed at the default rtol.
add_test(NAME verify.tolerance.copper_tiny_strain_elastic_1e-5 COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/verify_scene.sh
         $<TARGET_FILE:mgdriver> ${PROJECT_SOURCE_DIR} copper_tiny_strain_elastic_1e-5 tests/tolerance)
# Issue 11 item 3 (a): the tiny plastic ramps, whose plastic rate peaks at the ramp's end (a segment boundary row).
foreach(scene copper_tiny_plastic_adiabatic copper_tiny_plastic_isothermal)
  add_test(NAME verify.tolerance.${scene} COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/verify_scene.sh
           $<TARGET_FILE:mgdriver> ${PROJECT_SOURCE_DIR} ${scene} tests/tolerance)
endforeach()

# Regression: every shipped scene against its reference (reference/README.md says where each comes
# from), every column of the reference, with the shipped tolerances (reference/tolerances.txt).
set(MGD_RUN_SCENE bash ${CMAKE_CURRENT_SOURCE_DIR}/regression/run_scene.sh $<TARGET_FILE:mgdriver> ${PROJECT_SOURCE_DIR})
foreach(path ${MGD_SHIPPED_SCENES})
  string(REGEX REPLACE "\\.path$" "" scene ${path})
  set(ref reference/converged/${scene}.csv)
  if(NOT EXISTS ${PROJECT_SOURCE_DIR}/${ref})
    set(ref reference/closed_form/${scene}.csv)
  endif()
  add_test(NAME regression.${scene} COMMAND ${MGD_RUN_SCENE} ${scene} ${ref})
endforeach()
# Folder mode over every shipped scene (reference/scenes.txt) with the shipped tolerances; the JUnit and
# JSON reports checked against their schema (tests/regression/check_reports.py); also run by .ci/run.
add_test(NAME regression.folder COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/regression/compare_folder.sh
         $<TARGET_FILE:mgdriver> ${PROJECT_SOURCE_DIR})
add_test(NAME cli.compare COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_compare_cli.sh $<TARGET_FILE:mgdriver>
         ${PROJECT_SOURCE_DIR})

# The work-precision bench in its quick form (about 40 s here): it fails if a reference is not agreed
# by two integrators or if the speed target on the copper scenes is missed.
# (tests/cli/test_bench_cli.sh: the run, its progress and summary messages, and bench --sweep --quick -o)
add_test(NAME bench.quick COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_bench_cli.sh $<TARGET_FILE:mgdriver>
                                  ${PROJECT_SOURCE_DIR})
set_tests_properties(bench.quick PROPERTIES TIMEOUT 300 LABELS bench)

# Numerical stress suite (issue "Robustness" item 3): compression-limit approach, shocks, step-count
# ladders, strain rates 1e-3..1e9 /s, 1e4 cycles, 1000 rotations, melt and back, tension, extreme
# parameters.  Each case asserts an error bound or a clean failure; `ctest -L stress` runs it alone.
add_executable(mgd_stress_tests stress/test_stress.cpp)
target_link_libraries(mgd_stress_tests PRIVATE mgd GTest::gtest_main)
target_compile_options(mgd_stress_tests PRIVATE ${MGD_WARNINGS})
target_compile_definitions(mgd_stress_tests PRIVATE MGD_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# TIMEOUT is a hang guard, not a speed test: under ASan+UBSan the slowest (arkode-imex along the
# compression-limit ramps) takes about 60 s.
gtest_discover_tests(mgd_stress_tests PROPERTIES LABELS stress TIMEOUT 300 DISCOVERY_TIMEOUT 60)

# Physics fuzzing (issue #8 item 5): random materials, paths, integrators and tolerances, each run
# compared with a tight reference and with incremental's extrapolated limit (tests/physics_fuzz).
# Always built; `.ci/run` replays the regression cases (tests/physics_fuzz/cases, gating) and runs a
# fixed budget.  The ctests (a short seeded run and that replay) are registered only with
# -DMGD_PHYSICS_FUZZ_GATE=ON: they take 10-30 s on the Release build, far longer under the sanitizers.
option(MGD_PHYSICS_FUZZ_GATE "Register the physics-fuzz ctests (label physics_fuzz)" OFF)
add_executable(mgd_physics_fuzz physics_fuzz/physics_fuzz.cpp)
target_link_libraries(mgd_physics_fuzz PRIVATE mgd)
target_compile_options(mgd_physics_fuzz PRIVATE ${MGD_WARNINGS})
if(MGD_PHYSICS_FUZZ_GATE)
  add_test(NAME physics_fuzz.short COMMAND $<TARGET_FILE:mgd_physics_fuzz> --seconds 30 --seed 1 --timeout 60)
  file(GLOB MGD_PHYSICS_FUZZ_CASES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/physics_fuzz/cases/*.path)
  add_test(NAME physics_fuzz.regressions COMMAND $<TARGET_FILE:mgd_physics_fuzz> --replay ${MGD_PHYSICS_FUZZ_CASES})
  set_tests_properties(physics_fuzz.short physics_fuzz.regressions PROPERTIES LABELS physics_fuzz TIMEOUT 600)
endif()

# The MPI sweep (issue 12 item 3): with -DMGD_MPI=ON, a 2-rank sweep equals the single-process one and
# the direct run.  Without MGD_MPI the executable has no MPI and the test is not registered.
if(MGD_MPI)
  add_test(NAME sweep.mpi COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_sweep_mpi.sh $<TARGET_FILE:mgdriver> ${PROJECT_SOURCE_DIR})
  set_tests_properties(sweep.mpi PROPERTIES SKIP_RETURN_CODE 77)
endif()

# Validation (issue 12 items 1-2): every shipped scene without a closed form against an independent
# reference, reference/independent/SCENE.csv, made by reference/independent/mgref.py (a solver written for
# the purpose from SPEC.md, sharing no code with the library: implicit steps, Richardson over N, 2N, 4N).
# Per-column tolerances (reference/independent/tolerances.cmake): 10x mgref's own error estimate, at least
# 1e-7 of the column's scale.  The regression.* tests above stay as fast regression checks (converged runs
# of mgdriver itself, reference/converged/); the closed-form scenes are validated by their regression.* tests.
include(${PROJECT_SOURCE_DIR}/reference/independent/tolerances.cmake)
foreach(scene copper_uniaxial_strain_1e3 copper_uniaxial_strain_1e5 copper_hemgeos_uniaxial_strain_1e3
              copper_isentrope_ramp copper_cyclic_tension_compression copper_simple_shear_rotation
              pmma_uniaxial_strain_1e3 pmma_uniaxial_stress_1e3 pmma_nonlinear_uniaxial_strain_1e3
              pmma_nonlinear2_uniaxial_stress_1e3 simple_shear_gamma5_plastic_mgeos
              simple_shear_gamma5_plastic_hemgeos copper_scgl_uniaxial_strain_1e5 tungsten_sl_uniaxial_strain_1e4
              copper_shock_release copper_hugoniot)
  add_test(NAME validation.${scene} COMMAND ${MGD_RUN_SCENE} ${scene} reference/independent/${scene}.csv
           ${MGD_VALIDATION_${scene}})
  set_tests_properties(validation.${scene} PROPERTIES LABELS validation)
endforeach()
# A reshock (shock from a shocked state) of the seed copper with strength, and its release.
add_test(NAME validation.copper_reshock_release
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/validation/run_path.sh $<TARGET_FILE:mgdriver>
                 ${CMAKE_CURRENT_SOURCE_DIR}/validation/copper_reshock_release.path
                 ${PROJECT_SOURCE_DIR}/reference/independent/copper_reshock_release.csv
                 ${MGD_VALIDATION_copper_reshock_release})
set_tests_properties(validation.copper_reshock_release PROPERTIES LABELS validation)
# Shock physics (tests/validation/shock_physics.py, Python 3 stdlib): a hydrodynamic shock, reshock and
# release against an independent Rankine-Hugoniot solve and a quadrature of the release isentrope; the
# Hugoniot scene's Us(up) against Marsh (1980) by a chi-square test at the 1 % level.
find_program(MGD_PYTHON3 python3)
if(MGD_PYTHON3)
  add_test(NAME validation.shock_hydro_reshock_release
           COMMAND ${MGD_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/validation/shock_physics.py $<TARGET_FILE:mgdriver>
                   ${PROJECT_SOURCE_DIR} hydro)
  add_test(NAME validation.hugoniot_marsh1980_chi2
           COMMAND ${MGD_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/validation/shock_physics.py $<TARGET_FILE:mgdriver>
                   ${PROJECT_SOURCE_DIR} marsh)
  # mgref reproduces its committed reference (a coarser run, within its own error estimate): about 10 s.
  add_test(NAME validation.mgref_reproduces
           COMMAND ${MGD_PYTHON3} ${PROJECT_SOURCE_DIR}/reference/independent/generate.py --check
                   copper_uniaxial_strain_1e3)
  # Two-wave shocks and `mgdriver hugoniot` (issue 16, tests/validation/hugoniot_physics.py): the HEL and the
  # plastic wave against a closed-form RH solve, continuity at overdrive; the strengthless Hugoniot, its
  # release (isentrope quadrature), reshock and melt; Marsh (1980) with and without the split.
  foreach(mode twowave hydro marsh)
    add_test(NAME validation.hugoniot_${mode}
             COMMAND ${MGD_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/validation/hugoniot_physics.py $<TARGET_FILE:mgdriver>
                     ${PROJECT_SOURCE_DIR} ${mode})
    set_tests_properties(validation.hugoniot_${mode} PROPERTIES LABELS validation)
  endforeach()
  add_test(NAME cli.hugoniot COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_hugoniot_cli.sh $<TARGET_FILE:mgdriver>
                                     ${PROJECT_SOURCE_DIR})
  set_tests_properties(validation.shock_hydro_reshock_release validation.hugoniot_marsh1980_chi2
                       validation.mgref_reproduces PROPERTIES LABELS validation)
endif()
