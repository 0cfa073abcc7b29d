#pragma once
// Which of glibc's libm implementations this process runs. glibc (2.36 on Debian 12) picks
// at load time, by CPU, an FMA build of exp, log, pow, sin, cos, atan2 and others (when the
// CPU has AVX2 and FMA) or the SSE2 build; the two differ in the last bit of a few results.
// GLIBC_TUNABLES=glibc.cpu.hwcaps=-AVX2,-FMA makes an FMA machine run the SSE2 build, so
// machine dependence can be measured on one machine (docs/references.md).
#include <string>

namespace crossray {

// "fma" or "sse2", told apart by two probe values that are known to differ between them
// (pow and atan2 at fixed arguments), or "unknown (pow=..., atan2=...)" for a libm that gives
// neither (another glibc, another architecture).
std::string libmVariant();

}  // namespace crossray
