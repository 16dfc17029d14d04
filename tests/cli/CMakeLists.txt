# cli/: behaviour every `delam` command shares (nothing lost or overwritten, run.json status,
# -o normalisation, usage errors, --help and --version), end to end.
add_executable(delam_cli_smoke_tests smoke/reliability_test.cpp)
target_link_libraries(delam_cli_smoke_tests PRIVATE delam_test_support GTest::gtest_main)
add_dependencies(delam_cli_smoke_tests delam)
delam_set_target_options(delam_cli_smoke_tests)
gtest_discover_tests(delam_cli_smoke_tests PROPERTIES LABELS smoke DISCOVERY_TIMEOUT 60)

# Issue 23: the newer commands (study, report, validate, properties, calibrate, fvk, snapshot)
# as trustworthy as the old: one test per class of misbehaviour.
add_executable(delam_cli_hardening23_tests smoke/hardening23_test.cpp)
target_link_libraries(delam_cli_hardening23_tests PRIVATE delam_test_support nlohmann_json::nlohmann_json
                      GTest::gtest_main)
add_dependencies(delam_cli_hardening23_tests delam)
delam_set_target_options(delam_cli_hardening23_tests)
gtest_discover_tests(delam_cli_hardening23_tests PROPERTIES LABELS smoke DISCOVERY_TIMEOUT 60)
