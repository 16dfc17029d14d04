# Benchmarks (not tests): run them by hand, results go to README. See bench/README.md.
add_executable(delam_bench_dump_reader dump_reader_bench.cpp)
target_link_libraries(delam_bench_dump_reader PRIVATE delam::io delam::common fmt::fmt)
delam_set_target_options(delam_bench_dump_reader)

add_executable(delam_bench_coarse_kernel coarse_kernel_bench.cpp)
target_link_libraries(delam_bench_coarse_kernel PRIVATE delam::coarse delam::scenario fmt::fmt)
delam_set_target_options(delam_bench_coarse_kernel)

# Roofline ceilings of this CPU (FMA, divide, sqrt throughput; triad bandwidth) for bench/README.md.
add_executable(delam_bench_cpu_peaks cpu_peaks_bench.cpp)
delam_set_target_options(delam_bench_cpu_peaks)
if(DELAM_NATIVE_ARCH)
  # as delam_coarse; no errno so that the square-root loop vectorizes as the kernel's do
  target_compile_options(delam_bench_cpu_peaks PRIVATE -march=native -fno-math-errno)
endif()
find_package(OpenMP REQUIRED)
target_link_libraries(delam_bench_cpu_peaks PRIVATE OpenMP::OpenMP_CXX)
