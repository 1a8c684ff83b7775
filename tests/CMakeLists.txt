find_package(GTest REQUIRED)
include(GoogleTest)
add_executable(mgd_tests
  unit/test_eos.cpp
  unit/test_hardening.cpp
  unit/test_return_map.cpp
  unit/test_parser.cpp
  unit/test_plot.cpp
  unit/test_compare.cpp
  verification/test_material_point.cpp
  verification/test_incremental_order.cpp
  verification/test_sundials.cpp
)
target_link_libraries(mgd_tests PRIVATE mgd GTest::gtest_main)
target_compile_options(mgd_tests PRIVATE ${MGD_WARNINGS})
target_compile_definitions(mgd_tests PRIVATE MGD_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(mgd_tests DISCOVERY_TIMEOUT 60)

# Command-line contract: exit codes, help, atomic outputs.
add_test(NAME cli COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_cli.sh $<TARGET_FILE:mgdriver> ${PROJECT_SOURCE_DIR})
