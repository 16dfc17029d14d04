# fvk/: the FvK idealized wrinkle and its stress decay (issue 13, paper Appendix D).
add_executable(delam_fvk_unit_tests unit/fvk_unit_test.cpp)
target_link_libraries(delam_fvk_unit_tests PRIVATE delam::fvk GTest::gtest_main)
delam_set_target_options(delam_fvk_unit_tests)
gtest_discover_tests(delam_fvk_unit_tests PROPERTIES LABELS unit DISCOVERY_TIMEOUT 60)

add_executable(delam_fvk_smoke_tests smoke/fvk_smoke_test.cpp)
target_link_libraries(delam_fvk_smoke_tests PRIVATE delam_test_support delam::io
                      nlohmann_json::nlohmann_json GTest::gtest_main)
add_dependencies(delam_fvk_smoke_tests delam)
delam_set_target_options(delam_fvk_smoke_tests)
gtest_discover_tests(delam_fvk_smoke_tests PROPERTIES LABELS smoke TIMEOUT 600 DISCOVERY_TIMEOUT 60)
