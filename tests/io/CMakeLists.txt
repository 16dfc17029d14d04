# io/: LAMMPS data and dump files, H5MD, HDF5.
add_executable(delam_io_unit_tests
  unit/lammps_data_test.cpp
  unit/dump_reader_test.cpp
  unit/h5md_test.cpp)
find_package(HDF5 REQUIRED COMPONENTS C)  # h5md_test builds a hostile file with the C API
target_link_libraries(delam_io_unit_tests PRIVATE delam_test_support HDF5::HDF5 GTest::gtest_main)
delam_set_target_options(delam_io_unit_tests)
gtest_discover_tests(delam_io_unit_tests PROPERTIES LABELS unit DISCOVERY_TIMEOUT 60)

# the readers against files LAMMPS wrote, and against ase, MDAnalysis and h5py reading the same
add_executable(delam_io_xval_tests
  xval/readers_xval_test.cpp
  xval/h5md_xval_test.cpp)
target_link_libraries(delam_io_xval_tests PRIVATE delam_test_support nlohmann_json::nlohmann_json
                      GTest::gtest_main)
delam_set_target_options(delam_io_xval_tests)
gtest_discover_tests(delam_io_xval_tests PROPERTIES LABELS xval DISCOVERY_TIMEOUT 60)
