add_executable(delam
  main.cpp
  options.cpp
  atomistic_commands.cpp
  coarse_commands.cpp
  compare_commands.cpp
  fvk_commands.cpp
  properties_commands.cpp
  scalar_commands.cpp
  scenario_commands.cpp
  study_commands.cpp)
target_link_libraries(delam PRIVATE delam::study delam::fvk delam::properties delam::atomistic delam::compare delam::coarse delam::scalar delam::scenario delam::common
                      CLI11::CLI11 fmt::fmt nlohmann_json::nlohmann_json)
delam_set_target_options(delam)
