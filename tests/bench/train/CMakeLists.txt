# Training throughput (images/s, forward + backward, batch 32, all cores) of
# the default network, side by side with PyTorch through tools/bench.d/30-train.sh.
add_executable(train_bench train_bench.cpp)
hndp_target_defaults(train_bench)
target_link_libraries(train_bench PRIVATE hndp::trainer benchmark::benchmark)
