# DMP rollout 350x7, N = 10 (response map float/double, step integrator) and one
# region's Ceres fit. Reported with the PyTorch NDP loop by tools/bench.d/10-dmp.sh.
add_executable(dmp_bench dmp_bench.cpp)
hndp_target_defaults(dmp_bench)
target_link_libraries(dmp_bench PRIVATE hndp::runtime benchmark::benchmark benchmark::benchmark_main)
if(TARGET hndp_trainer)
  add_executable(dmp_fit_bench dmp_fit_bench.cpp)
  hndp_target_defaults(dmp_fit_bench)
  target_link_libraries(dmp_fit_bench PRIVATE hndp::trainer benchmark::benchmark
                                              benchmark::benchmark_main)
endif()
