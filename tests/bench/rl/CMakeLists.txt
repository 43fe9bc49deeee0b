# PPO update throughput (samples/s: forward + backward + clipping + Adam over
# epochs x minibatches) of PPO and NDP-PPO with the 2 x 100 tanh networks,
# beside the PyTorch peer through tools/bench.d/65-rl-ppo.sh.
if(TARGET hndp_rl_learn)
  add_executable(ppo_update_bench ppo_update_bench.cpp)
  hndp_target_defaults(ppo_update_bench)
  target_link_libraries(ppo_update_bench PRIVATE hndp::rl_learn benchmark::benchmark
                                                 benchmark::benchmark_main)
endif()

# RL environment throughput, one thread: environment steps per CPU second end
# to end (servo update, 5 physics substeps with gravity compensation,
# kinematics, reward, observation) for each task, beside raw mj_step on the
# same model and start states (the limit); and the scripted reference
# controllers' success per task and region (not a speed measurement). Both
# are reported by tools/bench.d/60-rl-env.sh.
if(TARGET hndp_rl)
  foreach(_bench IN ITEMS rl_env_bench rl_scripted_bench)
    add_executable(${_bench} ${_bench}.cpp)
    hndp_target_defaults(${_bench})
    target_link_libraries(${_bench} PRIVATE hndp::rl benchmark::benchmark benchmark::benchmark_main)
  endforeach()
endif()

# End-to-end training loop throughput (collection + PPO update) per CPU
# second, beside rl_env_bench's raw mj_step (tools/bench.d/67-rl-train.sh).
if(TARGET hndp_rl_driver)
  add_executable(rl_train_bench rl_train_bench.cpp)
  hndp_target_defaults(rl_train_bench)
  target_link_libraries(rl_train_bench PRIVATE hndp::rl_driver benchmark::benchmark
                                               benchmark::benchmark_main)
endif()
