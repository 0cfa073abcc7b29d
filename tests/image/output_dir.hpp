#pragma once
// A fresh, empty folder per test under the build tree: build/test-output/image/<name>.
#include <filesystem>
#include <string>

namespace crossray::test {

inline std::filesystem::path freshOutputDir(const std::string& name) {
  const std::filesystem::path dir =
      std::filesystem::path(CROSSRAY_BINARY_DIR) / "test-output" / "image" / name;
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

}  // namespace crossray::test
