add_executable(delam
  main.cpp
  atomistic_commands.cpp
  coarse_commands.cpp
  compare_commands.cpp
  scenario_commands.cpp
  study_commands.cpp)
target_link_libraries(delam PRIVATE delam::study delam::atomistic delam::compare delam::coarse delam::scenario delam::common
                      CLI11::CLI11 fmt::fmt)
delam_set_target_options(delam)
