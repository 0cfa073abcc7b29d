// What the libFuzzer targets share (tests/fuzz): a reader that takes a path gets each input
// as the only file of a temporary folder of the process's own.
#pragma once

#include <stdlib.h>  // mkdtemp

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <system_error>

namespace crossray::fuzz {

// A fresh folder under the temp folder ($TMPDIR), removed when the process exits normally.
class TempFolder {
 public:
  TempFolder() {
    std::string pattern =
        (std::filesystem::temp_directory_path() / "crossray-fuzz-XXXXXX").string();
    if (mkdtemp(pattern.data()) == nullptr) {
      std::perror(("fuzz: cannot create a temp folder " + pattern).c_str());
      std::abort();
    }
    path_ = pattern;
  }
  ~TempFolder() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  TempFolder(const TempFolder&) = delete;
  TempFolder& operator=(const TempFolder&) = delete;

  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
};

// Writes the input as `name` into the process's temp folder, after removing whatever an
// earlier input left there (so that an input never sees another one's files), and returns
// the file's path.
inline std::string writeInputFile(const std::string& name, const std::uint8_t* data,
                                  std::size_t size) {
  static const TempFolder folder;
  for (const auto& entry : std::filesystem::directory_iterator(folder.path())) {
    std::filesystem::remove_all(entry.path());
  }
  const std::filesystem::path path = folder.path() / name;
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  out.close();
  if (!out) {
    std::perror(("fuzz: cannot write " + path.string()).c_str());
    std::abort();
  }
  return path.string();
}

}  // namespace crossray::fuzz
