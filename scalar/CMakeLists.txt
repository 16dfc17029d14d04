find_package(Eigen3 CONFIG REQUIRED)
find_package(nlohmann_json CONFIG REQUIRED)
# CHOLMOD (Debian libsuitesparse-dev ships no CMake package): the supernodal sparse Cholesky the
# scalar model factorizes through Eigen's CholmodSupport.
find_path(DELAM_CHOLMOD_INCLUDE_DIR cholmod.h PATH_SUFFIXES suitesparse REQUIRED)
find_library(DELAM_CHOLMOD_LIBRARY cholmod REQUIRED)
find_library(DELAM_SUITESPARSECONFIG_LIBRARY suitesparseconfig REQUIRED)
add_library(delam_cholmod INTERFACE)
target_include_directories(delam_cholmod SYSTEM INTERFACE ${DELAM_CHOLMOD_INCLUDE_DIR})
target_link_libraries(delam_cholmod INTERFACE ${DELAM_CHOLMOD_LIBRARY} ${DELAM_SUITESPARSECONFIG_LIBRARY})
add_library(delam_scalar
  src/model.cpp
  src/commands.cpp)
add_library(delam::scalar ALIAS delam_scalar)
target_include_directories(delam_scalar PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(delam_scalar
  PUBLIC delam::scenario delam::common Eigen3::Eigen
  PRIVATE delam::io delam_cholmod fmt::fmt nlohmann_json::nlohmann_json)
delam_set_target_options(delam_scalar)
