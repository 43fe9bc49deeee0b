# Streaming-loop timing: wake-up lateness (jitter) of the absolute-deadline
# loop at 50 Hz and 1 kHz driving 7 simulated drives over the in-process bus,
# and the CPU cost of one master cycle. Reported by tools/bench.d/40-stream.sh.
add_executable(stream_bench stream_bench.cpp)
hndp_target_defaults(stream_bench)
target_include_directories(stream_bench PRIVATE ${PROJECT_SOURCE_DIR}/tests/bridge)
target_link_libraries(stream_bench PRIVATE hndp::firmware_bridge benchmark::benchmark)
# The shipped bus layout, read from the source tree (as the bridge tests do).
target_compile_definitions(stream_bench PRIVATE
  HNDP_BRIDGE_DEFAULT_CONFIG="${PROJECT_SOURCE_DIR}/firmware_bridge/config/panda_bus.json")
