# compare/: height fields, wrinkle metrics, registration, scores, loading runs, reports.
add_library(delam_compare_test_support STATIC support/analytic.cpp)
target_include_directories(delam_compare_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/support)
target_link_libraries(delam_compare_test_support PUBLIC delam::compare delam::io delam::scenario fmt::fmt)
delam_set_target_options(delam_compare_test_support)

add_executable(delam_compare_unit_tests
  unit/height_field_test.cpp
  unit/wrinkles_test.cpp
  unit/scores_test.cpp
  unit/load_test.cpp
  unit/hardening_test.cpp)
target_link_libraries(delam_compare_unit_tests PRIVATE delam_compare_test_support delam_test_support
                      GTest::gtest_main)
delam_set_target_options(delam_compare_unit_tests)
gtest_discover_tests(delam_compare_unit_tests PROPERTIES LABELS unit DISCOVERY_TIMEOUT 60)

add_executable(delam_compare_xval_tests xval/analytic_dumps_xval_test.cpp)
target_link_libraries(delam_compare_xval_tests PRIVATE delam_compare_test_support delam_test_support
                      nlohmann_json::nlohmann_json GTest::gtest_main)
delam_set_target_options(delam_compare_xval_tests)
gtest_discover_tests(delam_compare_xval_tests PROPERTIES LABELS xval DISCOVERY_TIMEOUT 60)

# `delam measure` / `delam compare` end to end. Each suite shares its runs (SetUpTestSuite), so
# each is one ctest test, selected from the one executable by its gtest filter.
add_executable(delam_compare_smoke_tests
  smoke/compare_cli_test.cpp
  smoke/hardening_cli_test.cpp)
target_link_libraries(delam_compare_smoke_tests PRIVATE delam_test_support delam::io
                      nlohmann_json::nlohmann_json GTest::gtest_main)
add_dependencies(delam_compare_smoke_tests delam)
delam_set_target_options(delam_compare_smoke_tests)
add_test(NAME delam_compare_smoke COMMAND delam_compare_smoke_tests --gtest_filter=CompareSmoke.*)
set_tests_properties(delam_compare_smoke PROPERTIES LABELS smoke TIMEOUT 600)
# issue 9: measure/compare hardening through the CLI (one suite: its two coarse runs are shared)
add_test(NAME delam_compare_hardening COMMAND delam_compare_smoke_tests
         --gtest_filter=CompareHardening.*)
set_tests_properties(delam_compare_hardening PROPERTIES LABELS smoke TIMEOUT 600)
# a 30-degree rotated layout through atomistic generate -> run (2 ranks) -> measure -> compare
add_test(NAME RotatedLayout.GenerateRunMeasureCompareAllPutTheParticlesWhereTheyAre
         COMMAND delam_compare_smoke_tests --gtest_filter=RotatedLayout.*)
set_tests_properties(RotatedLayout.GenerateRunMeasureCompareAllPutTheParticlesWhereTheyAre
                     PROPERTIES LABELS smoke PROCESSORS 2 TIMEOUT 1200)
# Coarse vs atomistic end to end: the CG model on the model-A smoke scenario, measured and
# compared with the atomistic run kept by the model-A open smoke test (tests/atomistic).
add_test(NAME CoarseVsAtomistic.TwoParticleScenarioMeasuredAndComparedEndToEnd
         COMMAND delam_compare_smoke_tests --gtest_filter=CoarseVsAtomistic.*)
set_tests_properties(CoarseVsAtomistic.TwoParticleScenarioMeasuredAndComparedEndToEnd PROPERTIES
  LABELS smoke TIMEOUT 600 FIXTURES_REQUIRED atomistic_A_open_run
  ENVIRONMENT DELAM_ATOMISTIC_A_RUN=${DELAM_ATOMISTIC_A_FIXTURE})
