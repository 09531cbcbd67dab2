# Benchmarks: each writes CSV under bench/results/ (quoted in the README). Not tests: no timed asserts.
add_executable(ff_bench_kernels bench_kernels.cpp)
target_link_libraries(ff_bench_kernels PRIVATE ff::core ff_warnings)
if(FF_WITH_GL)
  add_executable(ff_bench_hemicube bench_hemicube.cpp)
  target_link_libraries(ff_bench_hemicube PRIVATE ff::raster ff_warnings)
endif()
