# common/: errors, input files, atomic outputs and -o paths, run.json, progress, processes, units.
add_executable(delam_common_unit_tests
  unit/input_file_test.cpp
  unit/outputs_test.cpp
  unit/atomic_file_test.cpp
  unit/error_test.cpp
  unit/process_test.cpp
  unit/vec3_units_test.cpp)
target_link_libraries(delam_common_unit_tests PRIVATE delam_test_support GTest::gtest_main)
delam_set_target_options(delam_common_unit_tests)
gtest_discover_tests(delam_common_unit_tests PROPERTIES LABELS unit DISCOVERY_TIMEOUT 60)
