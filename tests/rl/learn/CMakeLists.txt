# The RL learning library (rl/learn): gradients against finite differences,
# PPO against the recorded PyTorch peer, normalisers, GAE, state bytes, and
# PPO / NDP-PPO learning a toy env written in the test.
hndp_add_gtest(NAME rl_learn_nn_test SOURCES nn_test.cpp LIBS hndp::rl_learn LABELS rl)
hndp_add_gtest(NAME rl_learn_ppo_test SOURCES ppo_loss_test.cpp normalizer_gae_test.cpp
                                         torch_match_test.cpp
               LIBS hndp::rl_learn LABELS rl)
hndp_add_gtest(NAME rl_learn_learning_test SOURCES learning_test.cpp LIBS hndp::rl_learn LABELS rl)
hndp_add_gtest(NAME rl_learn_rollout_test SOURCES rollout_state_test.cpp LIBS hndp::rl_learn
               LABELS rl)
hndp_add_gtest(NAME rl_learn_local_global_test SOURCES local_global_test.cpp LIBS hndp::rl_learn
               LABELS rl)
