find_package(tomlplusplus CONFIG REQUIRED)
find_package(nlohmann_json CONFIG REQUIRED)
add_library(delam_scenario
  src/scenario.cpp
  src/toml_reader.cpp
  src/lattice.cpp
  src/particle_field.cpp
  src/identity.cpp
  src/models.cpp)
add_library(delam::scenario ALIAS delam_scenario)
target_include_directories(delam_scenario PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(delam_scenario PUBLIC delam::common nlohmann_json::nlohmann_json PRIVATE tomlplusplus::tomlplusplus fmt::fmt)
delam_set_target_options(delam_scenario)
