find_package(HDF5 REQUIRED COMPONENTS C)

add_library(delam_io
  src/lammps_data.cpp
  src/lammps_dump_writer.cpp
  src/lammps_dump_reader.cpp
  src/mapped_file.cpp
  src/text_scan.cpp
  src/hdf5.cpp
  src/h5md.cpp
  src/vtu.cpp)
add_library(delam::io ALIAS delam_io)
target_include_directories(delam_io PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(delam_io PUBLIC delam::common PRIVATE fmt::fmt HDF5::HDF5 Threads::Threads)
delam_set_target_options(delam_io)
