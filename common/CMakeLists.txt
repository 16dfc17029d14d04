# The git revision delam was configured from (re-run cmake to refresh it); "unknown" outside git.
find_package(Git QUIET)
set(DELAM_GIT_REVISION "unknown")
if(GIT_FOUND)
  execute_process(COMMAND ${GIT_EXECUTABLE} describe --always --dirty --abbrev=12
                  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR} OUTPUT_VARIABLE _delam_git
                  OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET RESULT_VARIABLE _delam_git_rc)
  if(_delam_git_rc EQUAL 0 AND _delam_git)
    set(DELAM_GIT_REVISION "${_delam_git}")
  endif()
endif()
configure_file(src/version.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/version.cpp @ONLY)
add_library(delam_common
  src/error.cpp
  src/input_file.cpp
  src/atomic_output.cpp
  src/output_path.cpp
  src/confined_path.cpp
  src/memory_budget.cpp
  src/process.cpp
  src/progress.cpp
  src/run_manifest.cpp
  src/slurm_syntax.cpp
  ${CMAKE_CURRENT_BINARY_DIR}/version.cpp)
add_library(delam::common ALIAS delam_common)
target_include_directories(delam_common PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(delam_common PUBLIC fmt::fmt PRIVATE nlohmann_json::nlohmann_json)
delam_set_target_options(delam_common)
