# Policy: against an independent double-precision oracle of NETWORK.md, zero
# allocations over thousands of infers, argument errors, the safety gate.
# InferState (state-input models): the same, against its own oracle.
hndp_add_gtest(NAME policy_test
  SOURCES policy_oracle_test.cpp policy_test.cpp state_policy_oracle_test.cpp
          state_policy_test.cpp
  LIBS hndp::runtime hndp_test_alloc_counter Threads::Threads LABELS runtime)
# trainer/include for the header-only project RNG (hndp/trainer/rng.h) only.
target_include_directories(policy_test PRIVATE ${PROJECT_SOURCE_DIR}/tests/runtime/model
                                               ${PROJECT_SOURCE_DIR}/trainer/include)
