# delam::compare: the comparison layer (issue 4) -- one height field from any model's output,
# aligned in the scenario frame, profiled and measured with the paper's wrinkle metrics.
find_package(OpenCV REQUIRED COMPONENTS core imgproc ximgproc)

add_library(delam_compare
  src/sheet.cpp
  src/grid.cpp
  src/surface.cpp
  src/height.cpp
  src/wrinkles.cpp
  src/nucleus_wrinkles.cpp
  src/ridge_graph.cpp
  src/profiles.cpp
  src/registration.cpp
  src/metric_table.cpp
  src/scores.cpp
  src/report.cpp
  src/measure_files.cpp
  src/compare_runs.cpp)
add_library(delam::compare ALIAS delam_compare)
target_include_directories(delam_compare PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(delam_compare
  PUBLIC delam::scenario delam::io delam::common
  PRIVATE delam::coarse fmt::fmt nlohmann_json::nlohmann_json opencv_core opencv_imgproc opencv_ximgproc)
# plots.py is found next to the binary (bin/../share/delam, as installed and in the build tree)
# or, failing that, in the source tree.
target_compile_definitions(delam_compare PRIVATE DELAM_COMPARE_PYTHON_DIR="${CMAKE_CURRENT_SOURCE_DIR}/python")
delam_set_target_options(delam_compare)

configure_file(python/plots.py ${CMAKE_BINARY_DIR}/share/delam/plots.py COPYONLY)
install(FILES python/plots.py DESTINATION share/delam)
