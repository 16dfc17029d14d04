# atomistic/: the LAMMPS decks of models A and B, their setups, the runner and its monitor.
add_executable(delam_atomistic_unit_tests unit/atomistic_unit_test.cpp)
target_link_libraries(delam_atomistic_unit_tests PRIVATE delam::atomistic delam_test_support GTest::gtest_main)
delam_set_target_options(delam_atomistic_unit_tests)
gtest_discover_tests(delam_atomistic_unit_tests PROPERTIES LABELS unit DISCOVERY_TIMEOUT 60)

add_executable(delam_atomistic_xval_tests xval/atomistic_xval_test.cpp)
target_link_libraries(delam_atomistic_xval_tests PRIVATE delam::atomistic delam_test_support GTest::gtest_main)
delam_set_target_options(delam_atomistic_xval_tests)
gtest_discover_tests(delam_atomistic_xval_tests PROPERTIES LABELS xval DISCOVERY_TIMEOUT 60)

add_executable(delam_atomistic_smoke_tests smoke/atomistic_smoke_test.cpp)
target_link_libraries(delam_atomistic_smoke_tests PRIVATE delam_test_support nlohmann_json::nlohmann_json GTest::gtest_main)
add_dependencies(delam_atomistic_smoke_tests delam)
delam_set_target_options(delam_atomistic_smoke_tests)
# Each full-protocol run uses 2 MPI ranks (PROCESSORS keeps ctest -j from oversubscribing). The
# model-A open run is kept as the fixture of the coarse-vs-atomistic comparison (tests/compare).
# The periodic model-A and the open model-B runs (2 min together) carry the label `long` too:
# scripts/run-tests.sh leaves them to scripts/run-long-tests.sh to keep the suite within 25 min.
gtest_discover_tests(delam_atomistic_smoke_tests
                     TEST_FILTER "-AtomisticSmoke.ModelAOpen*:AtomisticSmoke.ModelAPeriodic*:AtomisticSmoke.ModelBOpen*"
                     PROPERTIES LABELS smoke PROCESSORS 2 DISCOVERY_TIMEOUT 60 TIMEOUT 900)
foreach(run ModelAPeriodicSheetEndsInContactAwayFromTheParticles
            ModelBOpenSheetEndsInContactAwayFromTheParticles)
  add_test(NAME AtomisticSmoke.${run}
           COMMAND delam_atomistic_smoke_tests --gtest_filter=AtomisticSmoke.${run})
  set_tests_properties(AtomisticSmoke.${run} PROPERTIES LABELS "smoke;long" PROCESSORS 2 TIMEOUT 900)
endforeach()
add_test(NAME AtomisticSmoke.ModelAOpenSheetEndsInContactAwayFromTheParticles
         COMMAND delam_atomistic_smoke_tests --gtest_filter=AtomisticSmoke.ModelAOpen*)
set_tests_properties(AtomisticSmoke.ModelAOpenSheetEndsInContactAwayFromTheParticles PROPERTIES
  LABELS smoke PROCESSORS 2 TIMEOUT 900 FIXTURES_SETUP atomistic_A_open_run
  ENVIRONMENT DELAM_ATOMISTIC_KEEP_RUN=${DELAM_ATOMISTIC_A_FIXTURE})

# ase and MDAnalysis read every data and dump file delam atomistic writes (Debian's python3)
add_test(NAME atomistic_python_readers
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/smoke/check_files.py $<TARGET_FILE:delam>
          ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/atomistic-python)
set_tests_properties(atomistic_python_readers PROPERTIES LABELS "smoke;python" TIMEOUT 300)
