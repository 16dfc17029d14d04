# docs/: every scenario key, study-file key and CLI option is mentioned in some docs/**/*.md
# (tests/docs/check_docs_complete.py reads the readers' sources and `delam ... --help`).
add_test(NAME DocsComplete.EveryKeyAndOptionDocumented
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_docs_complete.py $<TARGET_FILE:delam>
          ${PROJECT_SOURCE_DIR})
set_tests_properties(DocsComplete.EveryKeyAndOptionDocumented PROPERTIES LABELS unit TIMEOUT 120)
# docs/adding-a-{term,model,metric}.md name exactly the files a new row touches, found in the code
# by scripts/extension-files.sh's anchors (issue 25).
add_test(NAME ExtensionFiles.GuidesNameTheFilesANewRowTouches
  COMMAND bash ${PROJECT_SOURCE_DIR}/scripts/extension-files.sh --check)
set_tests_properties(ExtensionFiles.GuidesNameTheFilesANewRowTouches PROPERTIES LABELS unit TIMEOUT 60)
