#include "math/memory_budget.hpp"

#include <cctype>
#include <cstdio>
#include <cstdlib>

#include "math/errors.hpp"

namespace crossray {

std::uint64_t memoryBudgetBytes() {
  const char* env = std::getenv("CROSSRAY_MEMORY_LIMIT");
  if (env == nullptr || *env == '\0') return kDefaultMemoryBudget;
  const std::string text = env;
  std::size_t digits = 0;
  while (digits < text.size() && std::isdigit(static_cast<unsigned char>(text[digits]))) ++digits;
  const std::string suffix = text.substr(digits);
  int shift = -1;
  if (suffix.empty())
    shift = 0;
  else if (suffix == "K" || suffix == "k")
    shift = 10;
  else if (suffix == "M" || suffix == "m")
    shift = 20;
  else if (suffix == "G" || suffix == "g")
    shift = 30;
  else if (suffix == "T" || suffix == "t")
    shift = 40;
  if (digits == 0 || digits > 12 || shift < 0) {
    throw InputError("CROSSRAY_MEMORY_LIMIT is '" + text +
                     "': expected a whole number of bytes, optionally with K, M, G or T");
  }
  const std::uint64_t value = std::strtoull(text.substr(0, digits).c_str(), nullptr, 10);
  if (value == 0) throw InputError("CROSSRAY_MEMORY_LIMIT is '" + text + "': it must be positive");
  return value << shift;
}

std::string formatBytes(double bytes) {
  char text[64];
  if (bytes >= double(std::uint64_t(1) << 30))
    std::snprintf(text, sizeof text, "%.1f GiB", bytes / double(1 << 30));
  else if (bytes >= double(1 << 20))
    std::snprintf(text, sizeof text, "%.1f MiB", bytes / double(1 << 20));
  else
    std::snprintf(text, sizeof text, "%.0f bytes", bytes);
  return text;
}

void checkMemoryBudget(double bytes, const std::string& what) {
  const std::uint64_t budget = memoryBudgetBytes();
  if (!(bytes <= double(budget))) {
    throw InputError(what + " needs " + formatBytes(bytes) + ", more than the memory budget of " +
                     formatBytes(double(budget)) + " (CROSSRAY_MEMORY_LIMIT raises it)");
  }
}

}  // namespace crossray
