// The external test corpora (README, "Test data"): other projects' files that the robustness
// tests read in place (glTF validator files, tinygltf models, corrupt and damaged images,
// OpenEXR's test images). They are not in the repository; one setting finds them:
//   CROSSRAY_TEST_DATA  the environment variable, else the CMake cache variable of that name
//                       (default: ../shared/data beside the checkout, where CI provides it).
// A test that needs a corpus starts with CROSSRAY_NEED_TEST_DATA("sub/folder"): when that path
// is missing the test is skipped with one line naming the setting, or fails when the
// environment says CROSSRAY_REQUIRE_TEST_DATA=1 (CI sets it, so CI can never skip them).
#pragma once

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <string>

namespace crossray::test_data {

inline std::filesystem::path root() {
  const char* env = std::getenv("CROSSRAY_TEST_DATA");
  if (env != nullptr && *env != '\0') return env;
  return CROSSRAY_TEST_DATA_DEFAULT;
}

// A path inside the corpora; `relative` is relative to the root.
inline std::filesystem::path path(const std::string& relative) { return root() / relative; }

inline bool required() {
  const char* env = std::getenv("CROSSRAY_REQUIRE_TEST_DATA");
  return env != nullptr && std::string(env) == "1";
}

inline std::string missingMessage(const std::filesystem::path& missing) {
  return "test data not found: " + missing.string() +
         " (set CROSSRAY_TEST_DATA to the test-data folder; README, \"Test data\")";
}

}  // namespace crossray::test_data

// Skips the current test (fails it under CROSSRAY_REQUIRE_TEST_DATA=1) when the corpus path
// `relative` is missing. Use it at the top of a TEST body: both branches return from it.
#define CROSSRAY_NEED_TEST_DATA(relative)                                                \
  do {                                                                                   \
    const std::filesystem::path crossrayNeeded_ = ::crossray::test_data::path(relative); \
    if (!std::filesystem::exists(crossrayNeeded_)) {                                     \
      if (::crossray::test_data::required()) {                                           \
        FAIL() << ::crossray::test_data::missingMessage(crossrayNeeded_)                 \
               << ", and CROSSRAY_REQUIRE_TEST_DATA=1 makes that a failure";             \
      } else {                                                                           \
        GTEST_SKIP() << ::crossray::test_data::missingMessage(crossrayNeeded_);          \
      }                                                                                  \
    }                                                                                    \
  } while (0)
