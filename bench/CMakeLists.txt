# Google Benchmark programs (Debian libbenchmark-dev). Included by the top-level CMakeLists.txt
# when EELAB_BUILD_BENCH=ON and the benchmark package is found. Run them through
# scripts/bench.sh (Release build in build-bench/, repetitions, median table).

# One main() for all of them (bench/bench_main.cpp): each program defines register_benchmarks().
function(eelab_bench name)
  add_executable(${name} ${ARGN} bench_main.cpp)
  target_link_libraries(${name} PRIVATE eelab_sim benchmark::benchmark)
endfunction()

eelab_bench(eelab_bench_rhs bench_rhs.cpp)            # snake RHS, closed form vs Newton-Euler
eelab_bench(eelab_bench_run bench_run.cpp)            # full snake and ROV runs
eelab_bench(eelab_bench_alt bench_alt.cpp)            # experiment: M_θ factorisation (Cholesky / LLT / LU)
eelab_bench(eelab_bench_cvodes bench_cvodes.cpp)      # experiment: bare CVODES loop, solver variants
# ... and bare explicit loops (ARKODE ERKStep) for issue 14's stiffness question: ARKODE is in
# Debian's libsundials-dev already.
if(TARGET SUNDIALS::arkode_static)
  target_link_libraries(eelab_bench_cvodes PRIVATE SUNDIALS::arkode_static)
else()
  target_link_libraries(eelab_bench_cvodes PRIVATE SUNDIALS::arkode_shared)
endif()

add_custom_target(eelab_benchmarks DEPENDS eelab_bench_rhs eelab_bench_run eelab_bench_alt eelab_bench_cvodes)

# Opt-in experiment: the RHS benchmarks with the production model code recompiled for this CPU
# (-march=native), to measure what a native build would buy. Off by default: the binary is not
# portable and the sources are compiled a second time. Every translation unit that shares Eigen
# objects must use the same -march (Eigen's alignment, hence its ABI, depends on it): a bench
# compiled with -march=native but linked to the normal eelab_sim crashed (double free).
option(EELAB_BENCH_NATIVE "Also build eelab_bench_rhs_native (-march=native)" OFF)
if(EELAB_BENCH_NATIVE)
  add_executable(eelab_bench_rhs_native bench_rhs.cpp bench_main.cpp
    ${CMAKE_SOURCE_DIR}/models/gait.cpp ${CMAKE_SOURCE_DIR}/models/snake_model.cpp
    ${CMAKE_SOURCE_DIR}/models/snake_newton_euler.cpp ${CMAKE_SOURCE_DIR}/sim/snake_system.cpp
    ${CMAKE_SOURCE_DIR}/sim/run_spec.cpp)
  target_include_directories(eelab_bench_rhs_native PRIVATE ${CMAKE_SOURCE_DIR})
  target_link_libraries(eelab_bench_rhs_native PRIVATE Eigen3::Eigen benchmark::benchmark)
  target_compile_options(eelab_bench_rhs_native PRIVATE -march=native)
endif()
