configure_file(src/version.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/version.cpp @ONLY)
add_library(delam_common
  src/error.cpp
  src/input_file.cpp
  src/atomic_output.cpp
  src/process.cpp
  src/progress.cpp
  src/run_manifest.cpp
  ${CMAKE_CURRENT_BINARY_DIR}/version.cpp)
add_library(delam::common ALIAS delam_common)
target_include_directories(delam_common PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(delam_common PUBLIC fmt::fmt PRIVATE nlohmann_json::nlohmann_json)
delam_set_target_options(delam_common)
