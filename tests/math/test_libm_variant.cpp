// The libm probe (math/libm_variant.hpp) recognises the build of glibc's libm it runs on:
// Debian 12's glibc 2.36 on x86-64 has exactly two, and the regression suite's portability
// label runs crossray under the other one (GLIBC_TUNABLES) and checks what it records.
#include <gtest/gtest.h>

#include <cstdlib>
#include <string>

#include "math/libm_variant.hpp"

namespace crossray {
namespace {

TEST(LibmVariant, RecognisesTheBuildItRunsOn) {
  const std::string variant = libmVariant();
  EXPECT_TRUE(variant == "fma" || variant == "sse2") << variant;
  const char* tunables = std::getenv("GLIBC_TUNABLES");
  if (tunables != nullptr && std::string(tunables).find("-FMA") != std::string::npos) {
    EXPECT_EQ(variant, "sse2");
  } else if (__builtin_cpu_supports("fma") && __builtin_cpu_supports("avx2")) {
    EXPECT_EQ(variant, "fma");  // glibc's ifunc picks the FMA build on such a CPU
  }
}

}  // namespace
}  // namespace crossray
