find_package(GTest CONFIG REQUIRED)
include(GoogleTest)

add_library(delam_test_support STATIC support/support.cpp)
target_include_directories(delam_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/support)
target_link_libraries(delam_test_support PUBLIC delam::coarse delam::io delam::common GTest::gtest fmt::fmt)
target_compile_definitions(delam_test_support PUBLIC
  DELAM_BINARY="$<TARGET_FILE:delam>"
  DELAM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
delam_set_target_options(delam_test_support)

# unit: fast, pure C++ (analytic values, finite differences, invariants, file formats)
add_executable(delam_unit_tests
  unit/scenario_test.cpp
  unit/topology_test.cpp
  unit/terms_test.cpp
  unit/dynamics_test.cpp
  unit/lammps_data_test.cpp
  unit/lattice_kernel_test.cpp
  unit/force_field_test.cpp
  unit/run_test.cpp
  unit/input_file_test.cpp
  unit/outputs_test.cpp)
target_link_libraries(delam_unit_tests PRIVATE delam_test_support GTest::gtest_main)
delam_set_target_options(delam_unit_tests)
gtest_discover_tests(delam_unit_tests PROPERTIES LABELS unit DISCOVERY_TIMEOUT 60)

# xval: against the real LAMMPS executable (lmp on PATH, or DELAM_LMP)
add_executable(delam_xval_tests
  xval/coarse_parity_test.cpp
  xval/continue_lammps_test.cpp)
target_link_libraries(delam_xval_tests PRIVATE delam_test_support nlohmann_json::nlohmann_json
                      GTest::gtest_main)
delam_set_target_options(delam_xval_tests)
gtest_discover_tests(delam_xval_tests PROPERTIES LABELS xval DISCOVERY_TIMEOUT 60)

# smoke: the delam CLI end to end on reduced inputs, including every bad-input path
add_executable(delam_smoke_tests
  smoke/cli_test.cpp
  smoke/run_outputs_test.cpp
  smoke/reliability_test.cpp)
target_link_libraries(delam_smoke_tests PRIVATE delam_test_support GTest::gtest_main)
add_dependencies(delam_smoke_tests delam)
delam_set_target_options(delam_smoke_tests)
gtest_discover_tests(delam_smoke_tests PROPERTIES LABELS smoke DISCOVERY_TIMEOUT 60)

# ---- comparison layer (issue 4): readers, H5MD, height fields, wrinkle metrics, scores ----
add_library(delam_compare_test_support STATIC compare_support/analytic.cpp)
target_include_directories(delam_compare_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/compare_support)
target_link_libraries(delam_compare_test_support PUBLIC delam::compare delam::io delam::scenario fmt::fmt)
delam_set_target_options(delam_compare_test_support)

add_executable(delam_compare_unit_tests
  compare_unit/dump_reader_test.cpp
  compare_unit/h5md_test.cpp
  compare_unit/height_field_test.cpp
  compare_unit/wrinkles_test.cpp
  compare_unit/scores_test.cpp
  compare_unit/load_test.cpp
  compare_unit/hardening_test.cpp)
find_package(HDF5 REQUIRED COMPONENTS C)  # h5md_test builds a hostile file with the C API
target_link_libraries(delam_compare_unit_tests PRIVATE delam_compare_test_support delam_test_support
                      HDF5::HDF5 GTest::gtest_main)
delam_set_target_options(delam_compare_unit_tests)
gtest_discover_tests(delam_compare_unit_tests PROPERTIES LABELS unit DISCOVERY_TIMEOUT 60)

add_executable(delam_compare_xval_tests
  compare_xval/readers_xval_test.cpp
  compare_xval/h5md_xval_test.cpp
  compare_xval/analytic_dumps_xval_test.cpp)
target_link_libraries(delam_compare_xval_tests PRIVATE delam_compare_test_support delam_test_support
                      nlohmann_json::nlohmann_json GTest::gtest_main)
delam_set_target_options(delam_compare_xval_tests)
gtest_discover_tests(delam_compare_xval_tests PROPERTIES LABELS xval DISCOVERY_TIMEOUT 60)

add_executable(delam_compare_smoke_tests
  compare_smoke/compare_cli_test.cpp)
target_link_libraries(delam_compare_smoke_tests PRIVATE delam_test_support delam::io nlohmann_json::nlohmann_json
                      GTest::gtest_main)
add_dependencies(delam_compare_smoke_tests delam)
delam_set_target_options(delam_compare_smoke_tests)
# One ctest test: the suite's CG run and LAMMPS deck are made once (SetUpTestSuite), not per test.
add_test(NAME delam_compare_smoke COMMAND delam_compare_smoke_tests --gtest_filter=-CoarseVsAtomistic.*)
set_tests_properties(delam_compare_smoke PROPERTIES LABELS smoke TIMEOUT 600)

# issue 9: measure/compare hardening through the CLI (one suite: its two coarse runs are shared)
add_executable(delam_compare_hardening_tests compare_smoke/hardening_cli_test.cpp)
target_link_libraries(delam_compare_hardening_tests PRIVATE delam_test_support
                      nlohmann_json::nlohmann_json GTest::gtest_main)
add_dependencies(delam_compare_hardening_tests delam)
delam_set_target_options(delam_compare_hardening_tests)
add_test(NAME delam_compare_hardening COMMAND delam_compare_hardening_tests
         --gtest_filter=-RotatedLayout.*)
set_tests_properties(delam_compare_hardening PROPERTIES LABELS smoke TIMEOUT 600)
# a 30-degree rotated layout through atomistic generate -> run (2 ranks) -> measure -> compare
add_test(NAME RotatedLayout.GenerateRunMeasureCompareAllPutTheParticlesWhereTheyAre
         COMMAND delam_compare_hardening_tests --gtest_filter=RotatedLayout.*)
set_tests_properties(RotatedLayout.GenerateRunMeasureCompareAllPutTheParticlesWhereTheyAre
                     PROPERTIES LABELS smoke PROCESSORS 2 TIMEOUT 1200)

# ---- atomistic setups (issue 3) ----
add_executable(delam_atomistic_unit_tests atomistic/unit_test.cpp)
target_link_libraries(delam_atomistic_unit_tests PRIVATE delam::atomistic delam_test_support GTest::gtest_main)
delam_set_target_options(delam_atomistic_unit_tests)
gtest_discover_tests(delam_atomistic_unit_tests PROPERTIES LABELS unit DISCOVERY_TIMEOUT 60)

add_executable(delam_atomistic_xval_tests atomistic/xval_test.cpp)
target_link_libraries(delam_atomistic_xval_tests PRIVATE delam::atomistic delam_test_support GTest::gtest_main)
delam_set_target_options(delam_atomistic_xval_tests)
gtest_discover_tests(delam_atomistic_xval_tests PROPERTIES LABELS xval DISCOVERY_TIMEOUT 60)

add_executable(delam_atomistic_smoke_tests atomistic/smoke_test.cpp)
target_link_libraries(delam_atomistic_smoke_tests PRIVATE delam_test_support nlohmann_json::nlohmann_json GTest::gtest_main)
add_dependencies(delam_atomistic_smoke_tests delam)
delam_set_target_options(delam_atomistic_smoke_tests)
# Each full-protocol run uses 2 MPI ranks (PROCESSORS keeps ctest -j from oversubscribing). The
# model-A open run is kept as the fixture of the coarse-vs-atomistic comparison below.
set(DELAM_ATOMISTIC_A_FIXTURE ${CMAKE_CURRENT_BINARY_DIR}/fixtures/atomistic-A-open-smoke)
gtest_discover_tests(delam_atomistic_smoke_tests TEST_FILTER "-AtomisticSmoke.ModelAOpen*"
                     PROPERTIES LABELS smoke PROCESSORS 2 DISCOVERY_TIMEOUT 60 TIMEOUT 900)
add_test(NAME AtomisticSmoke.ModelAOpenSheetEndsInContactAwayFromTheParticles
         COMMAND delam_atomistic_smoke_tests --gtest_filter=AtomisticSmoke.ModelAOpen*)
set_tests_properties(AtomisticSmoke.ModelAOpenSheetEndsInContactAwayFromTheParticles PROPERTIES
  LABELS smoke PROCESSORS 2 TIMEOUT 900 FIXTURES_SETUP atomistic_A_open_run
  ENVIRONMENT DELAM_ATOMISTIC_KEEP_RUN=${DELAM_ATOMISTIC_A_FIXTURE})

# ase and MDAnalysis read every data and dump file delam atomistic writes (Debian's python3)
add_test(NAME atomistic_python_readers
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/atomistic/check_files.py $<TARGET_FILE:delam>
          ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/atomistic-python)
set_tests_properties(atomistic_python_readers PROPERTIES LABELS "smoke;python" TIMEOUT 300)

# final.vtu of a coarse run read by Debian's VTK (python3-vtk9) and meshio (python3-meshio)
add_test(NAME coarse_vtu_readers
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/python/check_vtu.py $<TARGET_FILE:delam>
          ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/vtu-python)
set_tests_properties(coarse_vtu_readers PROPERTIES LABELS "smoke;python" TIMEOUT 300)

# final.vtu of a scalar run read by VTK and meshio (the same io::write_vtu, quad cells)
add_test(NAME scalar_vtu_readers
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/python/check_scalar_vtu.py $<TARGET_FILE:delam>
          ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/scalar-vtu-python)
set_tests_properties(scalar_vtu_readers PROPERTIES LABELS "smoke;python" TIMEOUT 300)

# Coarse vs atomistic end to end: the CG model on the model-A smoke scenario, measured and
# compared with the atomistic run kept by the model-A open smoke test.
add_test(NAME CoarseVsAtomistic.TwoParticleScenarioMeasuredAndComparedEndToEnd
         COMMAND delam_compare_smoke_tests --gtest_filter=CoarseVsAtomistic.*)
set_tests_properties(CoarseVsAtomistic.TwoParticleScenarioMeasuredAndComparedEndToEnd PROPERTIES
  LABELS smoke TIMEOUT 600 FIXTURES_REQUIRED atomistic_A_open_run
  ENVIRONMENT DELAM_ATOMISTIC_A_RUN=${DELAM_ATOMISTIC_A_FIXTURE})

# ---- FvK idealized wrinkle and stress decay (issue 13, paper Appendix D) ----
add_executable(delam_fvk_unit_tests fvk/fvk_unit_test.cpp)
target_link_libraries(delam_fvk_unit_tests PRIVATE delam::fvk GTest::gtest_main)
delam_set_target_options(delam_fvk_unit_tests)
gtest_discover_tests(delam_fvk_unit_tests PROPERTIES LABELS unit DISCOVERY_TIMEOUT 60)

add_executable(delam_fvk_smoke_tests fvk/fvk_smoke_test.cpp)
target_link_libraries(delam_fvk_smoke_tests PRIVATE delam_test_support delam::io
                      nlohmann_json::nlohmann_json GTest::gtest_main)
add_dependencies(delam_fvk_smoke_tests delam)
delam_set_target_options(delam_fvk_smoke_tests)
gtest_discover_tests(delam_fvk_smoke_tests PROPERTIES LABELS smoke TIMEOUT 600 DISCOVERY_TIMEOUT 60)
# ---- material properties and calibration (issue 11) ----
find_package(tomlplusplus CONFIG REQUIRED)
add_executable(delam_properties_unit_tests properties/properties_unit_test.cpp)
target_link_libraries(delam_properties_unit_tests PRIVATE delam::properties delam_test_support
                      nlohmann_json::nlohmann_json tomlplusplus::tomlplusplus GTest::gtest_main)
delam_set_target_options(delam_properties_unit_tests)
gtest_discover_tests(delam_properties_unit_tests PROPERTIES LABELS unit DISCOVERY_TIMEOUT 60)

add_executable(delam_properties_xval_tests properties/properties_xval_test.cpp)
target_link_libraries(delam_properties_xval_tests PRIVATE delam::properties delam_test_support
                      GTest::gtest_main)
delam_set_target_options(delam_properties_xval_tests)
gtest_discover_tests(delam_properties_xval_tests PROPERTIES LABELS xval DISCOVERY_TIMEOUT 60)

add_executable(delam_properties_smoke_tests properties/properties_smoke_test.cpp)
target_link_libraries(delam_properties_smoke_tests PRIVATE delam_test_support
                      nlohmann_json::nlohmann_json GTest::gtest_main)
add_dependencies(delam_properties_smoke_tests delam)
delam_set_target_options(delam_properties_smoke_tests)
gtest_discover_tests(delam_properties_smoke_tests PROPERTIES LABELS smoke DISCOVERY_TIMEOUT 60 TIMEOUT 300)

# ---- scalar height-field model (issue 13, paper Appendix B) ----
add_executable(delam_scalar_unit_tests scalar/scalar_unit_test.cpp)
target_link_libraries(delam_scalar_unit_tests PRIVATE delam::scalar delam_test_support GTest::gtest_main)
delam_set_target_options(delam_scalar_unit_tests)
gtest_discover_tests(delam_scalar_unit_tests PROPERTIES LABELS unit DISCOVERY_TIMEOUT 60)

add_executable(delam_scalar_smoke_tests scalar/scalar_smoke_test.cpp)
target_link_libraries(delam_scalar_smoke_tests PRIVATE delam_test_support nlohmann_json::nlohmann_json GTest::gtest_main)
add_dependencies(delam_scalar_smoke_tests delam)
delam_set_target_options(delam_scalar_smoke_tests)
gtest_discover_tests(delam_scalar_smoke_tests PROPERTIES LABELS smoke DISCOVERY_TIMEOUT 60 TIMEOUT 300)

# ---- studies, reports, validate, Slurm (issue 12) ----
add_executable(delam_study_unit_tests study/study_unit_test.cpp study/study_report_unit_test.cpp)
target_link_libraries(delam_study_unit_tests PRIVATE delam::study delam_test_support GTest::gtest_main)
delam_set_target_options(delam_study_unit_tests)
gtest_discover_tests(delam_study_unit_tests PROPERTIES LABELS unit DISCOVERY_TIMEOUT 60)

add_executable(delam_study_smoke_tests study/study_smoke_test.cpp)
target_link_libraries(delam_study_smoke_tests PRIVATE delam::study delam_test_support nlohmann_json::nlohmann_json
                      GTest::gtest_main)
add_dependencies(delam_study_smoke_tests delam)
delam_set_target_options(delam_study_smoke_tests)
# One ctest test: the CG-only study runs once (SetUpTestSuite) and every assertion reads it.
add_test(NAME StudySmoke.TinyCgStudyRunReportResumeAndSlurm COMMAND delam_study_smoke_tests)
set_tests_properties(StudySmoke.TinyCgStudyRunReportResumeAndSlurm PROPERTIES
  LABELS smoke PROCESSORS 2 TIMEOUT 900
  ENVIRONMENT DELAM_STUDY_TEST_DIR=${CMAKE_CURRENT_BINARY_DIR}/study-smoke)
# `delam validate`: the built-in smoke validation study end to end (every model, LAMMPS on 2
# ranks), its JUnit file, and the report opened in headless Chromium.
add_test(NAME StudyValidateSmoke.SmokeValidationStudyEndToEnd
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/study/validate_smoke.sh $<TARGET_FILE:delam> ${PROJECT_SOURCE_DIR}
          ${CMAKE_CURRENT_BINARY_DIR}/study-validate)
set_tests_properties(StudyValidateSmoke.SmokeValidationStudyEndToEnd PROPERTIES
  LABELS smoke PROCESSORS 2 TIMEOUT 2400)
