#pragma once
// Writing small glTF files for the glTF tests: binary data packed into a buffer (as a data
// URI or a .bin file), JSON written by hand, a fresh folder per test.
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "math/errors.hpp"

namespace crossray::gltf_test {

namespace fs = std::filesystem;

// <build>/test-output/gltf/<name>, emptied.
inline fs::path freshDir(const std::string& name) {
  const fs::path dir = fs::path(CROSSRAY_BINARY_DIR) / "test-output" / "gltf" / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

inline void writeFile(const fs::path& path, const std::string& bytes) {
  std::ofstream out(path, std::ios::binary);
  out.write(bytes.data(), std::streamsize(bytes.size()));
}

inline std::string base64(const std::vector<std::uint8_t>& data) {
  static const char* kAlphabet = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  for (std::size_t i = 0; i < data.size(); i += 3) {
    const std::uint32_t b0 = data[i], b1 = i + 1 < data.size() ? data[i + 1] : 0u,
                        b2 = i + 2 < data.size() ? data[i + 2] : 0u;
    const std::uint32_t bits = b0 << 16 | b1 << 8 | b2;
    out += kAlphabet[(bits >> 18) & 63];
    out += kAlphabet[(bits >> 12) & 63];
    out += i + 1 < data.size() ? kAlphabet[(bits >> 6) & 63] : '=';
    out += i + 2 < data.size() ? kAlphabet[bits & 63] : '=';
  }
  return out;
}

// A buffer being filled: each add() appends values (4-byte aligned) and returns their offset.
struct Buffer {
  std::vector<std::uint8_t> bytes;

  template <class T>
  std::size_t add(const std::vector<T>& values) {
    while (bytes.size() % 4 != 0) bytes.push_back(0);
    const std::size_t offset = bytes.size();
    bytes.resize(offset + values.size() * sizeof(T));
    if (!values.empty())
      std::memcpy(bytes.data() + offset, values.data(), values.size() * sizeof(T));
    return offset;
  }
  std::string dataUri() const { return "data:application/octet-stream;base64," + base64(bytes); }
  // The "buffers" entry with the data embedded.
  std::string embedded() const {
    return R"({"byteLength": )" + std::to_string(bytes.size()) + R"(, "uri": ")" + dataUri() +
           R"("})";
  }
};

// A GLB holding `json` and, if not empty, `bin` (both padded to 4 bytes).
inline std::string glb(std::string json, std::vector<std::uint8_t> bin) {
  while (json.size() % 4 != 0) json += ' ';
  while (bin.size() % 4 != 0) bin.push_back(0);
  std::string out;
  auto u32 = [&](std::uint32_t v) {
    for (int i = 0; i < 4; ++i) out += char((v >> (8 * i)) & 0xFF);
  };
  const std::size_t total = 12 + 8 + json.size() + (bin.empty() ? 0 : 8 + bin.size());
  out += "glTF";
  u32(2);
  u32(std::uint32_t(total));
  u32(std::uint32_t(json.size()));
  out += "JSON";
  out += json;
  if (!bin.empty()) {
    u32(std::uint32_t(bin.size()));
    out += std::string("BIN\0", 4);
    out.append(reinterpret_cast<const char*>(bin.data()), bin.size());
  }
  return out;
}

// The InputError message of f(), or a marker that makes the assertions on it fail.
template <class F>
std::string errorOf(F f) {
  try {
    f();
  } catch (const InputError& e) { return e.what(); }
  return "<no error>";
}

inline bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

}  // namespace crossray::gltf_test
