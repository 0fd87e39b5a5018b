# soaring_bench: one Google Benchmark executable built from every
# bench/bench_*.cpp (globbed, so a new bench_<hot_path>.cpp is picked up on
# the next build). benchmark_main supplies main(): the bench files only
# define BENCHMARK(...)s. Run e.g.
#   build/dev/bench/soaring_bench --benchmark_filter=FourierWind
# Benchmarks are not registered with ctest: timings are never tests.

find_package(benchmark REQUIRED)

file(GLOB soaring_bench_sources CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/bench_*.cpp")

if(NOT soaring_bench_sources)
  message(STATUS "soaring: no bench/bench_*.cpp yet, soaring_bench not built")
  return()
endif()

add_executable(soaring_bench ${soaring_bench_sources})
target_link_libraries(soaring_bench PRIVATE benchmark::benchmark_main soaring::soaring soaring_dev_flags)
