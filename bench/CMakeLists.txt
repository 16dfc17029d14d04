# Benchmarks (not tests): run them by hand, results go to README. See bench/README.md.
add_executable(delam_bench_dump_reader dump_reader_bench.cpp)
target_link_libraries(delam_bench_dump_reader PRIVATE delam::io delam::common fmt::fmt)
delam_set_target_options(delam_bench_dump_reader)

add_executable(delam_bench_coarse_kernel coarse_kernel_bench.cpp)
target_link_libraries(delam_bench_coarse_kernel PRIVATE delam::coarse delam::scenario fmt::fmt)
delam_set_target_options(delam_bench_coarse_kernel)

# Issue 14's feasibility experiment: backward Euler with a finite-difference Jacobian and CHOLMOD
# (bench/README.md "Implicit integration"); delam_cholmod is the scalar model's CHOLMOD target.
add_executable(delam_bench_implicit_feasibility implicit_feasibility.cpp)
target_link_libraries(delam_bench_implicit_feasibility
  PRIVATE delam::coarse delam::scenario delam_cholmod Eigen3::Eigen fmt::fmt)
delam_set_target_options(delam_bench_implicit_feasibility)

# Roofline ceilings of this CPU (FMA, divide, sqrt throughput; triad bandwidth) for bench/README.md.
add_executable(delam_bench_cpu_peaks cpu_peaks_bench.cpp)
delam_set_target_options(delam_bench_cpu_peaks)
if(DELAM_NATIVE_ARCH)
  # as delam_coarse; no errno so that the square-root loop vectorizes as the kernel's do
  target_compile_options(delam_bench_cpu_peaks PRIVATE -march=native -fno-math-errno)
endif()
find_package(OpenMP REQUIRED)
target_link_libraries(delam_bench_cpu_peaks PRIVATE OpenMP::OpenMP_CXX)

# Issue 14: the cost of each preconditioner candidate of the implicit step, in force evaluations
# (CHOLMOD, and hypre's BoomerAMG, which Debian's libhypre-dev ships without a CMake package).
find_path(DELAM_HYPRE_INCLUDE_DIR HYPRE.h PATH_SUFFIXES hypre)
find_library(DELAM_HYPRE_LIBRARY HYPRE)
find_package(MPI COMPONENTS CXX)
if(DELAM_HYPRE_INCLUDE_DIR AND DELAM_HYPRE_LIBRARY AND MPI_CXX_FOUND)
  add_executable(delam_bench_preconditioner_costs preconditioner_costs.cpp)
  target_include_directories(delam_bench_preconditioner_costs SYSTEM PRIVATE
    ${DELAM_HYPRE_INCLUDE_DIR})
  target_link_libraries(delam_bench_preconditioner_costs
    PRIVATE delam::coarse delam::scenario delam_cholmod Eigen3::Eigen fmt::fmt
            ${DELAM_HYPRE_LIBRARY} MPI::MPI_CXX)
  delam_set_target_options(delam_bench_preconditioner_costs)
else()
  message(STATUS "delam: hypre or MPI not found (libhypre-dev): "
                 "delam_bench_preconditioner_costs is not built")
endif()

# Issue 24: the small-sheet cost, particle-steps/s at ~2 k, 10 k and 115 k particles.
add_executable(delam_bench_sheet_sizes sheet_size_bench.cpp)
target_link_libraries(delam_bench_sheet_sizes PRIVATE delam::coarse delam::scenario fmt::fmt)
delam_set_target_options(delam_bench_sheet_sizes)

# Issue 24: physical time per wall second at coarsening c = 1, 2, 4 on a >= 400 nm sheet.
add_executable(delam_bench_coarsening coarsening_bench.cpp)
target_link_libraries(delam_bench_coarsening PRIVATE delam::coarse delam::scenario fmt::fmt)
delam_set_target_options(delam_bench_coarsening)
