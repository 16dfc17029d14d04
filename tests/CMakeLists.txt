# The test suites mirror the source tree: tests/<component>/{unit,xval,smoke}/ hold the tests of
# <component>/ (cli/: end-to-end CLI behaviour that is no one component's), one executable
# delam_<component>_<label>_tests per label, ctest labels unit (pure C++), xval (against the real
# lmp) and smoke (the delam CLI end to end on reduced inputs). Shared helpers: support/ (C++),
# python/ (checkers used by several components).
find_package(GTest CONFIG REQUIRED)
include(GoogleTest)

add_library(delam_test_support STATIC support/support.cpp)
target_include_directories(delam_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/support)
target_link_libraries(delam_test_support PUBLIC delam::coarse delam::io delam::common GTest::gtest fmt::fmt)
target_compile_definitions(delam_test_support PUBLIC
  DELAM_BINARY="$<TARGET_FILE:delam>"
  DELAM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
delam_set_target_options(delam_test_support)

# Python checkers shared by several components (VTU readers, H5MD readers).
set(DELAM_TEST_PYTHON_DIR ${CMAKE_CURRENT_SOURCE_DIR}/python)
# The model-A open atomistic smoke run is kept here (atomistic/) for the coarse-vs-atomistic
# comparison (compare/): one path both directories see.
set(DELAM_ATOMISTIC_A_FIXTURE ${CMAKE_CURRENT_BINARY_DIR}/fixtures/atomistic-A-open-smoke)

add_subdirectory(common)
add_subdirectory(scenario)
add_subdirectory(io)
add_subdirectory(coarse)
add_subdirectory(scalar)
add_subdirectory(fvk)
add_subdirectory(atomistic)
add_subdirectory(compare)
add_subdirectory(properties)
add_subdirectory(study)
add_subdirectory(cli)
add_subdirectory(docs)
add_subdirectory(slurm)
