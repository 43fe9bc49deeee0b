// Tests that read the real MNIST digits tools/bootstrap caches skip, saying
// so, when it did not run (CI runs it, so there they run).
#pragma once

#include <gtest/gtest.h>

#include <filesystem>

#include "hndp/trainer/writing/mnist_digits.h"

#define HNDP_REQUIRE_MNIST_CACHE()                                                         \
  do {                                                                                     \
    if (!std::filesystem::exists(::hndp::trainer::writing::MnistCacheDir() + "/COMPLETE")) \
      GTEST_SKIP() << "no MNIST cache in " << ::hndp::trainer::writing::MnistCacheDir()    \
                   << ": run tools/bootstrap";                                             \
  } while (0)
