#include "alloc_counter.h"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cstdlib>
#include <memory>
#include <vector>

namespace {

// Keeps the optimiser from deleting allocations whose result is unused.
template <typename T>
void Escape(T* p) {
  asm volatile("" : : "g"(p) : "memory");
}

TEST(AllocationCounter, SeesOperatorNew) {
  hndp::test::AllocationScope scope;
  auto p = std::make_unique<int>(3);
  Escape(p.get());
  EXPECT_EQ(scope.Count(), 1u);
}

TEST(AllocationCounter, SeesMallocAndVectorGrowth) {
  hndp::test::AllocationScope scope;
  void* p = std::malloc(64);
  Escape(p);
  std::free(p);
  std::vector<double> v;
  v.reserve(100);
  Escape(v.data());
  EXPECT_EQ(scope.Count(), 2u);
}

TEST(AllocationCounter, SeesEigenDynamicMatrices) {
  hndp::test::AllocationScope scope;
  Eigen::MatrixXf m = Eigen::MatrixXf::Ones(64, 64);
  Escape(m.data());
  EXPECT_GE(scope.Count(), 1u);
}

TEST(AllocationCounter, CountsNothingForStackWork) {
  hndp::test::AllocationScope scope;
  Eigen::Matrix4f m = Eigen::Matrix4f::Identity();
  m = m * m;
  Escape(m.data());
  EXPECT_EQ(scope.Count(), 0u);
}

}  // namespace
