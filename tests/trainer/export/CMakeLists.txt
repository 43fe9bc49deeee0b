hndp_add_gtest(NAME trainer_export_test SOURCES export_test.cpp
               LIBS hndp::trainer hndp_test_scratch_dir LABELS trainer)
