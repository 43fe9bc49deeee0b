# Inference latency of the default policy network (Policy::Infer end to end,
# one thread) and of its conv layers, side by side with PyTorch / OpenCV DNN
# through tools/bench.d/20-infer.sh.
add_executable(infer_bench infer_bench.cpp)
hndp_target_defaults(infer_bench)
target_include_directories(infer_bench PRIVATE ${PROJECT_SOURCE_DIR}/runtime/src)
target_link_libraries(infer_bench PRIVATE hndp::runtime benchmark::benchmark)

# One RL policy decision (Policy::InferState on the paper's 2 x 100 tanh state
# network), beside PyTorch through tools/bench.d/25-infer-state.sh.
add_executable(state_infer_bench state_infer_bench.cpp)
hndp_target_defaults(state_infer_bench)
# trainer/include for the header-only project RNG (hndp/trainer/rng.h) only.
target_include_directories(state_infer_bench PRIVATE ${PROJECT_SOURCE_DIR}/trainer/include)
target_link_libraries(state_infer_bench PRIVATE hndp::runtime benchmark::benchmark)
