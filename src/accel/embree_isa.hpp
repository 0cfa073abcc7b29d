#pragma once
// Which of Embree's kernels a render uses, so that machine dependence can be measured on one
// machine (docs/references.md, "Machine dependence"). Embree 3 picks at run time the best of
// the instruction sets it was built with (Debian 12: SSE2, SSE4.2, AVX, AVX2, AVX-512) that
// the CPU supports; its kernels round differently (packet widths, FMA), so a triangle mesh's
// hits can differ in the last bits between machines. The environment variable
//   CROSSRAY_EMBREE_CONFIG=isa=NAME | max_isa=NAME
// makes crossray run as a machine of that ISA would (Embree's own device configuration keys;
// NAME one of sse2, sse4.2, avx, avx2, avx512). Analytic shapes are crossray's own code and do
// not depend on it.
#include <string>
#include <vector>

namespace crossray {

// The instruction sets of Embree's kernels, from the oldest.
const std::vector<std::string>& embreeIsaNames();

// Those of embreeIsaNames() this CPU (and its operating system) can run.
std::vector<std::string> supportedEmbreeIsas();

// The validated ISA part of an Embree device configuration: "" (Embree's choice),
// "isa=NAME" or "max_isa=NAME". Throws InputError naming `source` (e.g. the environment
// variable) for anything else, and for an ISA this CPU cannot run.
std::string checkedEmbreeIsaConfig(const std::string& config, const std::string& source);

// checkedEmbreeIsaConfig of the environment's CROSSRAY_EMBREE_CONFIG ("" when unset).
std::string embreeIsaConfigFromEnvironment();

// The ISA of the kernels Embree runs under a checked configuration: the best supported one
// at or below a max_isa, or exactly an isa.
std::string effectiveEmbreeIsa(const std::string& checkedConfig);

}  // namespace crossray
