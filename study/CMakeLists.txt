# delam::study: studies (cases from axes over scenario keys, a local job pool of delam child
# processes, a resumable manifest), static HTML reports with JUnit output, Slurm arrays. Above
# coarse/atomistic/compare (it runs them as child processes of the delam binary), below cli.
find_package(OpenSSL REQUIRED)
find_package(tomlplusplus CONFIG REQUIRED)

add_library(delam_study
  src/study_file.cpp
  src/runner.cpp
  src/model_steps.cpp
  src/manifest.cpp
  src/manifest_shape.cpp
  src/report.cpp
  src/html.cpp
  src/slurm.cpp
  src/slurm_options.cpp
  src/slurm_status.cpp)
add_library(delam::study ALIAS delam_study)
target_include_directories(delam_study PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(delam_study
  PUBLIC delam::compare delam::scenario delam::common nlohmann_json::nlohmann_json
  PRIVATE delam::properties fmt::fmt tomlplusplus::tomlplusplus OpenSSL::Crypto)
target_compile_definitions(delam_study PRIVATE
  DELAM_STUDIES_DIR="${PROJECT_SOURCE_DIR}/inputs/studies"
  DELAM_STUDY_PYTHON_DIR="${CMAKE_CURRENT_SOURCE_DIR}/python")
delam_set_target_options(delam_study)

configure_file(python/study_plots.py ${CMAKE_BINARY_DIR}/share/delam/study_plots.py COPYONLY)
install(FILES python/study_plots.py DESTINATION share/delam)
