# study/: studies, reports, validate, Slurm (issue 12).
add_executable(delam_study_unit_tests unit/study_unit_test.cpp unit/study_report_unit_test.cpp
               unit/study_slurm_unit_test.cpp unit/model_steps_unit_test.cpp
               unit/html_unit_test.cpp)
target_link_libraries(delam_study_unit_tests PRIVATE delam::study delam_test_support GTest::gtest_main)
# model_steps.hpp: the study's internal half of the model registry; html.hpp: the report's writer.
target_include_directories(delam_study_unit_tests PRIVATE ${PROJECT_SOURCE_DIR}/study/src)
delam_set_target_options(delam_study_unit_tests)
gtest_discover_tests(delam_study_unit_tests PROPERTIES LABELS unit DISCOVERY_TIMEOUT 60)

add_executable(delam_study_smoke_tests smoke/study_smoke_test.cpp)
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
# ranks), its JUnit file, and the report opened in headless Chromium. Label `long` too (5 min:
# the main job itself, ./scripts/run-main.sh): scripts/run-long-tests.sh runs it.
add_test(NAME StudyValidateSmoke.SmokeValidationStudyEndToEnd
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/smoke/validate_smoke.sh $<TARGET_FILE:delam> ${PROJECT_SOURCE_DIR}
          ${CMAKE_CURRENT_BINARY_DIR}/study-validate)
set_tests_properties(StudyValidateSmoke.SmokeValidationStudyEndToEnd PROPERTIES
  LABELS "smoke;long" PROCESSORS 2 TIMEOUT 2400)
# `delam study emit-slurm`: every refused value a usage error in one line (issue 23 section 4).
add_test(NAME StudyCli.EmitSlurmRefusesValuesThatCannotGoIntoAScript
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/unit/emit_slurm_cli_test.sh $<TARGET_FILE:delam>
          ${CMAKE_CURRENT_SOURCE_DIR}/smoke/tiny-cg.toml ${CMAKE_CURRENT_BINARY_DIR}/emit-slurm-cli)
set_tests_properties(StudyCli.EmitSlurmRefusesValuesThatCannotGoIntoAScript PROPERTIES
  LABELS unit TIMEOUT 60)
# The resolution ladder at smoke size (issue 24): the c = 1, 2, 4 study and its ladder report.
add_test(NAME StudyLadderSmoke.CoarseningLadderRunsAndReports
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/smoke/ladder_smoke.py $<TARGET_FILE:delam>
          ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/ladder-smoke)
set_tests_properties(StudyLadderSmoke.CoarseningLadderRunsAndReports PROPERTIES
  LABELS "smoke;python" PROCESSORS 1 TIMEOUT 300)
# The report's centre-height figure puts every group of one base scenario on one figure, so
# that the paper's Fig. 5 files (one group per layer count) get the s / n^(1/4) collapse.
add_test(NAME StudyPlots.CentreHeightFigureSpansGroupsOfOneBaseScenario
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/unit/study_plots_test.py ${PROJECT_SOURCE_DIR}
          ${CMAKE_CURRENT_BINARY_DIR}/study-plots-unit)
set_tests_properties(StudyPlots.CentreHeightFigureSpansGroupsOfOneBaseScenario PROPERTIES
  LABELS "unit;python" TIMEOUT 120)
