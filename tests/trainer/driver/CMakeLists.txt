hndp_add_gtest(NAME trainer_driver_test
               SOURCES labels_test.cpp config_test.cpp loop_test.cpp scene_seeds_test.cpp
                       scene_diagnostics_test.cpp
               LIBS hndp::trainer hndp_test_scratch_dir LABELS trainer)
hndp_add_gtest(NAME trainer_table1_test SOURCES table1_test.cpp
               LIBS hndp::trainer hndp_test_scratch_dir LABELS trainer)
hndp_add_gtest(NAME trainer_writing_loop_test SOURCES writing_loop_test.cpp
               LIBS hndp::trainer hndp_test_images hndp_test_scratch_dir LABELS trainer)
