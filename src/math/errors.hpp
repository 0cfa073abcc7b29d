#pragma once
#include <stdexcept>
#include <string>

namespace crossray {

// Bad input handed to us by a user (scene value, file, transform, parameter).
// The CLI maps it to exit code 2; the message names the file:line:column or the value.
class InputError : public std::runtime_error {
 public:
  explicit InputError(const std::string& message) : std::runtime_error(message) {}
};

// A failure while rendering or writing (exit code 3).
class RenderError : public std::runtime_error {
 public:
  explicit RenderError(const std::string& message) : std::runtime_error(message) {}
};

}  // namespace crossray
