# Benchmarks (not tests): run them by hand, results go to README. See bench/README.md.
add_executable(delam_bench_dump_reader dump_reader_bench.cpp)
target_link_libraries(delam_bench_dump_reader PRIVATE delam::io delam::common fmt::fmt)
delam_set_target_options(delam_bench_dump_reader)

add_executable(delam_bench_coarse_kernel coarse_kernel_bench.cpp)
target_link_libraries(delam_bench_coarse_kernel PRIVATE delam::coarse delam::scenario fmt::fmt)
delam_set_target_options(delam_bench_coarse_kernel)
