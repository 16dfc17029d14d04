# delam::fvk: the paper's FvK idealized wrinkle (Appendix D) -- Airy stress by FFT (FFTW), decay
# slices and power-law fits shared with the coarse model's stress measurement. A sibling of
# coarse/: depends on common/ and io/ only.
find_package(PkgConfig REQUIRED)
# Debian's libfftw3-dev ships no CMake package configuration, only fftw3.pc.
pkg_check_modules(FFTW3 REQUIRED IMPORTED_TARGET fftw3)

add_library(delam_fvk
  src/wrinkle.cpp
  src/airy.cpp
  src/power_law.cpp
  src/study.cpp)
add_library(delam::fvk ALIAS delam_fvk)
target_include_directories(delam_fvk PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(delam_fvk
  PUBLIC delam::common
  PRIVATE delam::io fmt::fmt nlohmann_json::nlohmann_json PkgConfig::FFTW3)
target_compile_definitions(delam_fvk PRIVATE DELAM_FVK_PYTHON_DIR="${CMAKE_CURRENT_SOURCE_DIR}/python")
delam_set_target_options(delam_fvk)

# fvk_plots.py is found next to the binary (bin/../share/delam) or in the source tree.
configure_file(python/fvk_plots.py ${CMAKE_BINARY_DIR}/share/delam/fvk_plots.py COPYONLY)
install(FILES python/fvk_plots.py DESTINATION share/delam)
