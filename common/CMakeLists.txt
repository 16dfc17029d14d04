# The git revision delam was built from, written at every build (only rewritten when it changes).
set(DELAM_GIT_REVISION_CPP ${CMAKE_CURRENT_BINARY_DIR}/git_revision.cpp)
add_custom_target(delam_git_revision
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DOUTPUT=${DELAM_GIT_REVISION_CPP}
          -P ${PROJECT_SOURCE_DIR}/cmake/DelamGitRevision.cmake
  BYPRODUCTS ${DELAM_GIT_REVISION_CPP}
  COMMENT "git revision for provenance")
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
  ${CMAKE_CURRENT_BINARY_DIR}/version.cpp
  ${DELAM_GIT_REVISION_CPP})
add_dependencies(delam_common delam_git_revision)
add_library(delam::common ALIAS delam_common)
target_include_directories(delam_common PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(delam_common PUBLIC fmt::fmt PRIVATE nlohmann_json::nlohmann_json)
delam_set_target_options(delam_common)
