# delam::properties (issue 11): the same virtual experiments (2D elastic constants, bending
# rigidity, adhesion curve) on the native CG, its exported LAMMPS deck and AIREBO graphene on
# models A and B; `delam properties` and `delam calibrate`.
find_package(nlohmann_json CONFIG REQUIRED)
find_package(Eigen3 CONFIG REQUIRED)
find_package(tomlplusplus CONFIG REQUIRED)
add_library(delam_properties
  src/analysis.cpp
  src/lammps_runner.cpp
  src/coarse_experiments.cpp
  src/atomistic_experiments.cpp
  src/model_experiments.cpp
  src/properties.cpp
  src/calibrate.cpp
  src/reference_values.cpp
  src/fvk_from_run.cpp)
add_library(delam::properties ALIAS delam_properties)
target_include_directories(delam_properties PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(delam_properties
  PUBLIC delam::coarse delam::atomistic delam::fvk delam::scenario delam::common
  PRIVATE delam::compare
  PRIVATE fmt::fmt nlohmann_json::nlohmann_json Eigen3::Eigen tomlplusplus::tomlplusplus)
delam_set_target_options(delam_properties)
# properties_plots.py is found next to the binary (bin/../share/delam) or in the source tree.
target_compile_definitions(delam_properties PRIVATE
  DELAM_PROPERTIES_PYTHON_DIR="${CMAKE_CURRENT_SOURCE_DIR}/python")
configure_file(python/properties_plots.py ${CMAKE_BINARY_DIR}/share/delam/properties_plots.py COPYONLY)
install(FILES python/properties_plots.py DESTINATION share/delam)
