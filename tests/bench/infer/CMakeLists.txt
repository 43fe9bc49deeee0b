# Inference latency of the default policy network (Policy::Infer end to end,
# one thread) and of its conv layers, side by side with PyTorch / OpenCV DNN
# through tools/bench.d/20-infer.sh.
add_executable(infer_bench infer_bench.cpp)
hndp_target_defaults(infer_bench)
target_include_directories(infer_bench PRIVATE ${PROJECT_SOURCE_DIR}/runtime/src)
target_link_libraries(infer_bench PRIVATE hndp::runtime benchmark::benchmark)
