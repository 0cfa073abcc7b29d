#pragma once
// SHA-256 (FIPS 180-4, identical to 180-2 for this function), for the scene hash recorded in
// every image header and for comparing files.
#include <array>
#include <cstdint>
#include <span>
#include <string>
#include <string_view>

namespace crossray {

class Sha256 {
 public:
  using Digest = std::array<std::uint8_t, 32>;

  Sha256();
  void update(std::span<const std::uint8_t> bytes);
  void update(std::string_view text);
  // Pads and returns the digest; the object is then reset for a new message.
  Digest finish();

  static std::string toHex(const Digest& digest);  // 64 lower-case hex digits

 private:
  void compress(const std::uint8_t* block);

  std::array<std::uint32_t, 8> state_;
  std::array<std::uint8_t, 64> buffer_{};
  std::size_t buffered_ = 0;
  std::uint64_t totalBytes_ = 0;
};

std::string sha256Hex(std::string_view data);
// Hashes a file's bytes. Throws InputError naming the file if it cannot be opened or read.
std::string sha256File(const std::string& path);

}  // namespace crossray
