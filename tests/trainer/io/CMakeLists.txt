hndp_add_gtest(NAME dmp_io_test SOURCES demo_csv_test.cpp dmp_params_json_test.cpp plot_test.cpp
               LIBS hndp::trainer hndp_test_scratch_dir LABELS trainer)
