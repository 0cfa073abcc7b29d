#include "accel/embree_isa.hpp"

#include <algorithm>
#include <cstdlib>

#include "math/errors.hpp"

namespace crossray {

namespace {

// What Embree requires of the CPU for each kernel set (its common/sys/sysinfo.h: SSE4.2 with
// POPCNT; AVX2 with FMA3, BMI1 and BMI2; AVX-512 "SKX" with F, CD, DQ, BW and VL).
bool cpuRuns(const std::string& isa) {
  __builtin_cpu_init();
  if (isa == "sse2") return true;  // every x86-64 CPU
  if (isa == "sse4.2") return __builtin_cpu_supports("sse4.2") && __builtin_cpu_supports("popcnt");
  if (isa == "avx") return __builtin_cpu_supports("avx");
  if (isa == "avx2") {
    return __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma") &&
           __builtin_cpu_supports("bmi") && __builtin_cpu_supports("bmi2");
  }
  if (isa == "avx512") {
    return cpuRuns("avx2") && __builtin_cpu_supports("avx512f") &&
           __builtin_cpu_supports("avx512cd") && __builtin_cpu_supports("avx512dq") &&
           __builtin_cpu_supports("avx512bw") && __builtin_cpu_supports("avx512vl");
  }
  return false;
}

std::string joined(const std::vector<std::string>& names) {
  std::string out;
  for (const std::string& n : names) out += (out.empty() ? "" : ", ") + n;
  return out;
}

}  // namespace

const std::vector<std::string>& embreeIsaNames() {
  static const std::vector<std::string> names = {"sse2", "sse4.2", "avx", "avx2", "avx512"};
  return names;
}

std::vector<std::string> supportedEmbreeIsas() {
  std::vector<std::string> out;
  for (const std::string& isa : embreeIsaNames()) {
    if (cpuRuns(isa)) out.push_back(isa);
  }
  return out;
}

std::string checkedEmbreeIsaConfig(const std::string& config, const std::string& source) {
  if (config.empty()) return "";
  const std::size_t eq = config.find('=');
  const std::string key = config.substr(0, eq);
  const std::string value = eq == std::string::npos ? "" : config.substr(eq + 1);
  if (eq == std::string::npos || (key != "isa" && key != "max_isa")) {
    throw InputError(source + " is '" + config +
                     "': expected isa=NAME or max_isa=NAME with NAME one of " +
                     joined(embreeIsaNames()));
  }
  const auto& names = embreeIsaNames();
  if (std::find(names.begin(), names.end(), value) == names.end()) {
    throw InputError(source + " is '" + config + "': unknown instruction set '" + value +
                     "' (one of " + joined(names) + ")");
  }
  if (!cpuRuns(value) && key == "isa") {
    throw InputError(source + " is '" + config + "': this CPU cannot run Embree's " + value +
                     " kernels (it runs " + joined(supportedEmbreeIsas()) + ")");
  }
  return config;
}

std::string embreeIsaConfigFromEnvironment() {
  const char* env = std::getenv("CROSSRAY_EMBREE_CONFIG");
  return checkedEmbreeIsaConfig(env ? env : "", "CROSSRAY_EMBREE_CONFIG");
}

std::string effectiveEmbreeIsa(const std::string& checkedConfig) {
  const std::size_t eq = checkedConfig.find('=');
  if (eq != std::string::npos && checkedConfig.substr(0, eq) == "isa")
    return checkedConfig.substr(eq + 1);
  const std::string cap =
      eq == std::string::npos ? embreeIsaNames().back() : checkedConfig.substr(eq + 1);
  std::string best = "sse2";
  for (const std::string& isa : embreeIsaNames()) {
    if (cpuRuns(isa)) best = isa;
    if (isa == cap) break;
  }
  return best;
}

}  // namespace crossray
