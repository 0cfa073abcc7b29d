#include "input/file_read.hpp"

#include <filesystem>
#include <fstream>

#include "math/errors.hpp"
#include "math/input_files.hpp"

namespace crossray {
namespace {

template <typename Buffer>
Buffer readWhole(const std::string& path, const std::string& label, std::uintmax_t maxBytes) {
  requireRegularFile(path, label);
  std::error_code ec;
  const std::uintmax_t size = std::filesystem::file_size(path, ec);
  if (ec) throw InputError(label + " cannot be read: " + ec.message());
  if (size > maxBytes) {
    throw InputError(label + " is " + std::to_string(size) + " bytes, more than the limit of " +
                     std::to_string(maxBytes));
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(label + " cannot be opened");
  Buffer data(static_cast<std::size_t>(size), 0);
  in.read(reinterpret_cast<char*>(data.data()), static_cast<std::streamsize>(size));
  data.resize(static_cast<std::size_t>(in.gcount()));  // it may have shrunk meanwhile
  if (in.bad()) throw InputError(label + " cannot be read");
  return data;
}

}  // namespace

std::vector<std::uint8_t> readFileBytes(const std::string& path, const std::string& label,
                                        std::uintmax_t maxBytes) {
  return readWhole<std::vector<std::uint8_t>>(path, label, maxBytes);
}

std::string readFileLimited(const std::string& path, std::uintmax_t maxBytes,
                            std::string_view what) {
  return readWhole<std::string>(path, path + ": " + std::string(what), maxBytes);
}

}  // namespace crossray
