# Policy: against an independent double-precision oracle of NETWORK.md, zero
# allocations over thousands of infers, argument errors, the safety gate.
hndp_add_gtest(NAME policy_test
  SOURCES policy_oracle_test.cpp policy_test.cpp
  LIBS hndp::runtime hndp_test_alloc_counter Threads::Threads LABELS runtime)
target_include_directories(policy_test PRIVATE ${PROJECT_SOURCE_DIR}/tests/runtime/model)
