hndp_add_gtest(NAME trainer_nn_layers_test
               SOURCES layers_test.cpp heads_test.cpp
               LIBS hndp::trainer LABELS trainer)
hndp_add_gtest(NAME trainer_nn_network_test
               SOURCES network_test.cpp checkpoint_test.cpp
               LIBS hndp::trainer hndp_test_scratch_dir LABELS trainer)
