find_package(nlohmann_json CONFIG REQUIRED)
add_library(delam_coarse
  src/topology.cpp
  src/model.cpp
  src/terms/bond_harmonic.cpp
  src/terms/improper_harmonic.cpp
  src/terms/external.cpp
  src/dynamics.cpp
  src/protocol.cpp
  src/lammps_files.cpp
  src/commands.cpp
  src/stability.cpp)
add_library(delam::coarse ALIAS delam_coarse)
target_include_directories(delam_coarse PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(delam_coarse
  PUBLIC delam::scenario delam::io delam::common
  PRIVATE fmt::fmt nlohmann_json::nlohmann_json)
delam_set_target_options(delam_coarse)
