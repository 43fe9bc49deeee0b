# Safety check: limits, start/end at rest, reporting, zero allocations.
hndp_add_gtest(NAME safety_test SOURCES safety_test.cpp
  LIBS hndp::runtime hndp_test_alloc_counter LABELS runtime)
