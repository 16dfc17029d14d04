# coarse/: the native CG model (terms, both force fields, dynamics, runs, checkpoints, LAMMPS
# export) and `delam coarse` end to end.
add_executable(delam_coarse_unit_tests
  unit/topology_test.cpp
  unit/terms_test.cpp
  unit/dynamics_test.cpp
  unit/lammps_files_test.cpp
  unit/lattice_kernel_test.cpp
  unit/force_field_test.cpp
  unit/run_test.cpp
  unit/fast_constraints_test.cpp
  unit/interpolate_test.cpp
  unit/constants_test.cpp)
target_link_libraries(delam_coarse_unit_tests PRIVATE delam_test_support GTest::gtest_main)
delam_set_target_options(delam_coarse_unit_tests)
gtest_discover_tests(delam_coarse_unit_tests PROPERTIES LABELS unit DISCOVERY_TIMEOUT 60)

# against the real LAMMPS executable (lmp on PATH, or DELAM_LMP)
add_executable(delam_coarse_xval_tests
  xval/coarse_parity_test.cpp
  xval/continue_lammps_test.cpp
  xval/approach_lammps_test.cpp)
target_link_libraries(delam_coarse_xval_tests PRIVATE delam_test_support nlohmann_json::nlohmann_json
                      GTest::gtest_main)
delam_set_target_options(delam_coarse_xval_tests)
gtest_discover_tests(delam_coarse_xval_tests PROPERTIES LABELS xval DISCOVERY_TIMEOUT 60)

# `delam coarse` end to end on reduced inputs, including every bad-input path
add_executable(delam_coarse_smoke_tests
  smoke/cli_test.cpp
  smoke/run_outputs_test.cpp)
target_link_libraries(delam_coarse_smoke_tests PRIVATE delam_test_support GTest::gtest_main)
add_dependencies(delam_coarse_smoke_tests delam)
delam_set_target_options(delam_coarse_smoke_tests)
gtest_discover_tests(delam_coarse_smoke_tests PROPERTIES LABELS smoke DISCOVERY_TIMEOUT 60)

# final.vtu of a coarse run read by Debian's VTK (python3-vtk9) and meshio (python3-meshio)
add_test(NAME coarse_vtu_readers
  COMMAND /usr/bin/python3 ${DELAM_TEST_PYTHON_DIR}/check_vtu.py $<TARGET_FILE:delam>
          ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/vtu-python)
set_tests_properties(coarse_vtu_readers PROPERTIES LABELS "smoke;python" TIMEOUT 300)
