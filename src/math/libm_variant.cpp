#include "math/libm_variant.hpp"

#include <cmath>
#include <cstdio>

namespace crossray {

namespace {

// Arguments at which glibc 2.36's FMA and SSE2 builds round differently (found by comparing
// both builds on 2 x 10^5 random arguments), with each build's result.
struct Probe {
  double x, y;
  double fma, sse2;
};
constexpr Probe kPow{0x1.2e5adccb143c7p+0, 0x1.f5d1cf1a98ba4p+0, 0x1.62bf78f6cc5f5p+0,
                     0x1.62bf78f6cc5f4p+0};
constexpr Probe kAtan2{-0x1.a08267ccd496p-1, 0x1.10b4f5afe3db6p+0, -0x1.4deb2d0bb29fbp-1,
                       -0x1.4deb2d0bb29fcp-1};

std::string hex(double v) {
  char text[40];
  std::snprintf(text, sizeof text, "%a", v);
  return text;
}

}  // namespace

std::string libmVariant() {
  // volatile: the compiler must call the library, not fold the constants itself.
  volatile double px = kPow.x, py = kPow.y, ay = kAtan2.x, ax = kAtan2.y;
  const double p = std::pow(px, py);
  const double a = std::atan2(ay, ax);
  if (p == kPow.fma && a == kAtan2.fma) return "fma";
  if (p == kPow.sse2 && a == kAtan2.sse2) return "sse2";
  return "unknown (pow=" + hex(p) + ", atan2=" + hex(a) + ")";
}

}  // namespace crossray
