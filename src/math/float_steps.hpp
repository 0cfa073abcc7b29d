#pragma once
// Neighbouring floats, and doubles rounded to the float on a chosen side: how the Embree
// accelerator widens a double-precision interval or box so Embree's float tests lose nothing.
// std::nextafter gives the same floats through a library call, which every ray of a packet
// would pay two or more times; adjacent floats of one sign have adjacent bit patterns.
#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>

namespace crossray {

// std::nextafter(f, -infinity) for a non-NaN f.
inline float nextFloatDown(float f) {
  if (f == 0.0f) return -std::numeric_limits<float>::denorm_min();
  if (f == -std::numeric_limits<float>::infinity()) return f;
  const auto bits = std::bit_cast<std::uint32_t>(f);
  return std::bit_cast<float>(f > 0.0f ? bits - 1 : bits + 1);
}

// std::nextafter(f, +infinity) for a non-NaN f.
inline float nextFloatUp(float f) {
  if (f == 0.0f) return std::numeric_limits<float>::denorm_min();
  if (f == std::numeric_limits<float>::infinity()) return f;
  const auto bits = std::bit_cast<std::uint32_t>(f);
  return std::bit_cast<float>(f > 0.0f ? bits + 1 : bits - 1);
}

// The largest float at or below x, and the smallest at or above it (x within the float range
// or infinite: the callers check representable() first).
// Without branches (every lane of a ray packet rounds its interval): a step is one away from
// the rounded f's bit pattern, towards zero for a step down from a positive f or up from a
// negative one. Zero needs no case of its own: a step up only ever leaves +0 (x > 0 rounds
// to +0, never -0) and a step down only -0, and one step from either is the signed smallest
// denormal, as nextFloatUp and nextFloatDown give.
inline float roundedDown(double x) {
  const float f = static_cast<float>(x);
  const auto bits = std::bit_cast<std::uint32_t>(f);
  const std::uint32_t step = static_cast<double>(f) > x ? 1u : 0u;
  return std::bit_cast<float>(std::signbit(f) ? bits + step : bits - step);
}

inline float roundedUp(double x) {
  const float f = static_cast<float>(x);
  const auto bits = std::bit_cast<std::uint32_t>(f);
  const std::uint32_t step = static_cast<double>(f) < x ? 1u : 0u;
  return std::bit_cast<float>(std::signbit(f) ? bits - step : bits + step);
}

// The smallest double magnitude whose float rounding reaches `limit` (a positive finite float)
// under round-to-nearest-even: |x| < limit and |float(x)| < limit hold together exactly when
// |x| < roundsToAtLeast(limit), so one double comparison decides both (and fails for NaN).
// Halfway between limit and the float below it, a tie rounds to the even one of the two: if
// that is the one below, the midpoint itself still rounds below and the threshold is the next
// double up.
constexpr double roundsToAtLeast(float limit) {
  const auto bits = std::bit_cast<std::uint32_t>(limit);
  const double below = static_cast<double>(std::bit_cast<float>(bits - 1));
  const double midpoint = (below + static_cast<double>(limit)) / 2.0;  // exact: 25 bits
  if ((bits - 1) % 2 != 0) return midpoint;
  return std::bit_cast<double>(std::bit_cast<std::uint64_t>(midpoint) + 1);
}

}  // namespace crossray
