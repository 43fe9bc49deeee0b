// Heap-allocation counter for tests: proves that a code path allocates nothing.
//
//   hndp::test::AllocationScope scope;   // starts counting
//   ... code under test ...
//   EXPECT_EQ(scope.Count(), 0u);
//
// Counts operator new (all forms) and malloc/calloc/realloc/aligned_alloc/
// posix_memalign called from code linked into the test binary.
#pragma once

#include <cstddef>

namespace hndp::test {

class AllocationScope {
 public:
  AllocationScope();
  ~AllocationScope();
  AllocationScope(const AllocationScope&) = delete;
  AllocationScope& operator=(const AllocationScope&) = delete;
  // Allocations since construction.
  size_t Count() const;

 private:
  size_t start_;
};

// Total allocations counted since the program started (counting is always on).
size_t TotalAllocations();

}  // namespace hndp::test
