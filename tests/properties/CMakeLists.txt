# properties/: material properties and calibration (issue 11).
find_package(tomlplusplus CONFIG REQUIRED)
add_executable(delam_properties_unit_tests unit/properties_unit_test.cpp
               unit/reference_values_test.cpp)
target_link_libraries(delam_properties_unit_tests PRIVATE delam::properties delam_test_support
                      nlohmann_json::nlohmann_json tomlplusplus::tomlplusplus GTest::gtest_main)
delam_set_target_options(delam_properties_unit_tests)
gtest_discover_tests(delam_properties_unit_tests PROPERTIES LABELS unit DISCOVERY_TIMEOUT 60)

add_executable(delam_properties_xval_tests xval/properties_xval_test.cpp)
target_link_libraries(delam_properties_xval_tests PRIVATE delam::properties delam_test_support
                      GTest::gtest_main)
delam_set_target_options(delam_properties_xval_tests)
gtest_discover_tests(delam_properties_xval_tests PROPERTIES LABELS xval DISCOVERY_TIMEOUT 60)

add_executable(delam_properties_smoke_tests smoke/properties_smoke_test.cpp)
target_link_libraries(delam_properties_smoke_tests PRIVATE delam_test_support
                      nlohmann_json::nlohmann_json GTest::gtest_main)
add_dependencies(delam_properties_smoke_tests delam)
delam_set_target_options(delam_properties_smoke_tests)
gtest_discover_tests(delam_properties_smoke_tests PROPERTIES LABELS smoke DISCOVERY_TIMEOUT 60 TIMEOUT 300)
