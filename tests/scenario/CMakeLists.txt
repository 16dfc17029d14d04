# scenario/: the TOML scenario and the CG lattice.
add_executable(delam_scenario_unit_tests unit/scenario_test.cpp unit/model_registry_test.cpp)
target_link_libraries(delam_scenario_unit_tests PRIVATE delam_test_support GTest::gtest_main)
delam_set_target_options(delam_scenario_unit_tests)
gtest_discover_tests(delam_scenario_unit_tests PROPERTIES LABELS unit DISCOVERY_TIMEOUT 60)
