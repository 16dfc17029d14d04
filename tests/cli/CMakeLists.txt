# cli/: behaviour every `delam` command shares (nothing lost or overwritten, run.json status,
# -o normalisation, usage errors, --help and --version), end to end.
add_executable(delam_cli_smoke_tests smoke/reliability_test.cpp)
target_link_libraries(delam_cli_smoke_tests PRIVATE delam_test_support GTest::gtest_main)
add_dependencies(delam_cli_smoke_tests delam)
delam_set_target_options(delam_cli_smoke_tests)
gtest_discover_tests(delam_cli_smoke_tests PROPERTIES LABELS smoke DISCOVERY_TIMEOUT 60)
