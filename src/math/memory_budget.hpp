#pragma once
// The memory budget (README, "Limits"): the largest amount of memory one render may plan to
// allocate for its frame buffers, AOVs, output image, tessellations and textures. Each is
// estimated and checked before it is allocated, so an oversized request is a clear input error
// (exit 2) instead of an allocation failure half way. Default 16 GiB (it fits a 24 GiB machine
// with room for the process itself); the environment variable CROSSRAY_MEMORY_LIMIT overrides
// it, in bytes or with a K, M, G or T suffix (powers of 1024), e.g. CROSSRAY_MEMORY_LIMIT=64G.
#include <cstdint>
#include <string>

namespace crossray {

inline constexpr std::uint64_t kDefaultMemoryBudget = std::uint64_t(16) << 30;

// The budget in bytes. Throws InputError naming CROSSRAY_MEMORY_LIMIT for a malformed value.
std::uint64_t memoryBudgetBytes();

// "12.5 GiB", "300 MiB", "4096 bytes".
std::string formatBytes(double bytes);

// Throws InputError "<what> needs <bytes>, more than the memory budget of <budget>
// (CROSSRAY_MEMORY_LIMIT)" when `bytes` exceeds the budget.
void checkMemoryBudget(double bytes, const std::string& what);

}  // namespace crossray
