#include "math/input_files.hpp"

#include <filesystem>

#include "math/errors.hpp"

namespace crossray {

void requireRegularFile(const std::string& path, const std::string& label) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::file_status status = fs::status(path, ec);  // follows links: their target counts
  if (ec || !fs::exists(status)) throw InputError(label + " not found");
  if (fs::is_directory(status)) throw InputError(label + " is a folder, not a file");
  if (!fs::is_regular_file(status)) {
    throw InputError(label +
                     " is not a regular file (a FIFO, socket or device would block "
                     "or never end)");
  }
}

bool sameFile(const std::string& a, const std::string& b) {
  std::error_code ec;
  const bool same = std::filesystem::equivalent(a, b, ec);
  return !ec && same;
}

}  // namespace crossray
