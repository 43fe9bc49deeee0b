# hndp::io: atomic writes, whole-file reads, error types, clock, comma lists; the runtime's
# header-only constants and SplitMix64. Built in HNDP_RUNTIME_ONLY too, so the
# sanitizer run (label runtime) covers it.
hndp_add_gtest(NAME io_test
  SOURCES atomic_file_test.cpp read_file_test.cpp quoted_test.cpp decimal_test.cpp error_test.cpp comma_list_test.cpp utc_clock_test.cpp
          splitmix64_test.cpp
  LIBS hndp::io hndp::runtime hndp_test_scratch_dir LABELS "deploy;runtime")
