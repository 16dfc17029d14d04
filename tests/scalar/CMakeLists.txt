# scalar/: the scalar height-field model (issue 13, paper Appendix B).
add_executable(delam_scalar_unit_tests unit/scalar_unit_test.cpp)
target_link_libraries(delam_scalar_unit_tests PRIVATE delam::scalar delam_test_support GTest::gtest_main)
delam_set_target_options(delam_scalar_unit_tests)
gtest_discover_tests(delam_scalar_unit_tests PROPERTIES LABELS unit DISCOVERY_TIMEOUT 60)

add_executable(delam_scalar_smoke_tests smoke/scalar_smoke_test.cpp)
target_link_libraries(delam_scalar_smoke_tests PRIVATE delam_test_support nlohmann_json::nlohmann_json GTest::gtest_main)
add_dependencies(delam_scalar_smoke_tests delam)
delam_set_target_options(delam_scalar_smoke_tests)
gtest_discover_tests(delam_scalar_smoke_tests PROPERTIES LABELS smoke DISCOVERY_TIMEOUT 60 TIMEOUT 300)

# final.vtu of a scalar run read by VTK and meshio (the same io::write_vtu, quad cells)
add_test(NAME scalar_vtu_readers
  COMMAND /usr/bin/python3 ${DELAM_TEST_PYTHON_DIR}/check_scalar_vtu.py $<TARGET_FILE:delam>
          ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/scalar-vtu-python)
set_tests_properties(scalar_vtu_readers PROPERTIES LABELS "smoke;python" TIMEOUT 300)
