find_package(nlohmann_json CONFIG REQUIRED)
find_package(OpenMP REQUIRED COMPONENTS CXX)
add_library(delam_coarse
  src/topology.cpp
  src/model.cpp
  src/reference_driver.cpp
  src/force_field.cpp
  src/dynamics.cpp
  src/protocol.cpp
  src/lammps_files.cpp
  src/commands.cpp
  src/stability.cpp
  src/constants.cpp
  src/describe.cpp
  src/lattice_kernel.cpp
  src/minimize.cpp
  src/checkpoint.cpp
  src/run.cpp
  src/vtk.cpp
  src/trajectory.cpp
  src/interpolate.cpp
  src/from_run.cpp)
add_library(delam::coarse ALIAS delam_coarse)
target_include_directories(delam_coarse PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(delam_coarse
  PUBLIC delam::scenario delam::io delam::common
  PRIVATE fmt::fmt nlohmann_json::nlohmann_json OpenMP::OpenMP_CXX)
delam_set_target_options(delam_coarse)
# The kernel's SIMD loops need two flags that change no computed value:
# -fno-math-errno: sqrt() must not set errno, or loops calling it are not vectorized;
# -fno-trapping-math: the evaluators' selects (clamps, the acos' two branches) may compute both
# sides in every lane. Without it GCC if-converts them only with AVX-512 masks; on AVX2 the
# bending loop stayed scalar (2.95x slower per thread on a Zen 3; bench/README.md).
set_source_files_properties(src/lattice_kernel.cpp PROPERTIES COMPILE_OPTIONS
                            "-fno-math-errno;-fno-trapping-math")
if(DELAM_NATIVE_ARCH)
  # The SIMD force loops are written for the machine they run on (AVX2/AVX-512 where present).
  target_compile_options(delam_coarse PRIVATE -march=native)
endif()
