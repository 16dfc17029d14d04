find_package(nlohmann_json CONFIG REQUIRED)
add_library(delam_atomistic
  src/setup.cpp
  src/deck.cpp
  src/protocol_lmp.cpp
  src/run_monitor.cpp
  src/commands.cpp)
add_library(delam::atomistic ALIAS delam_atomistic)
target_include_directories(delam_atomistic PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(delam_atomistic
  PUBLIC delam::scenario delam::io delam::common
  PRIVATE fmt::fmt nlohmann_json::nlohmann_json)
delam_set_target_options(delam_atomistic)
