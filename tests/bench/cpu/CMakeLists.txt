# One core's measured FMA peak per vector width, the CPU model and its cache
# sizes: what the benchmark ratios are read against (tools/bench.d/20-infer.sh,
# 30-train.sh).
add_executable(cpu_peak cpu_peak.cpp)
hndp_target_defaults(cpu_peak)
