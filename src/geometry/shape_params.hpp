#pragma once
#include <cmath>
#include <string>
#include <string_view>

#include "math/errors.hpp"

namespace crossray {

// Construction-time validation shared by every shape: a bad parameter is rejected with a
// message naming the shape, the parameter and its value, never turned into a NaN hit.
inline double requirePositive(std::string_view shape, std::string_view parameter, double value) {
  if (!std::isfinite(value) || !(value > 0.0)) {
    throw InputError(std::string(shape) + ": " + std::string(parameter) +
                     " must be a finite positive number, got " + std::to_string(value));
  }
  return value;
}

}  // namespace crossray
