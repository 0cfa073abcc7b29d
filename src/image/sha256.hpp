#pragma once
// SHA-256 (FIPS 180-4), OpenSSL's (libcrypto, which stays out of this header), for the scene
// hash recorded in every image header and for comparing files.
#include <array>
#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <string_view>

namespace crossray {

class Sha256 {
 public:
  using Digest = std::array<std::uint8_t, 32>;

  Sha256();
  ~Sha256();
  Sha256(const Sha256&) = delete;
  Sha256& operator=(const Sha256&) = delete;

  void update(std::span<const std::uint8_t> bytes);
  void update(std::string_view text);
  // Pads and returns the digest; the object is then reset for a new message.
  Digest finish();

  static std::string toHex(const Digest& digest);  // 64 lower-case hex digits

 private:
  struct Context;
  std::unique_ptr<Context> context_;
};

std::string sha256Hex(std::string_view data);
// Hashes a file's bytes. Throws InputError naming the file if it cannot be opened or read.
std::string sha256File(const std::string& path);

}  // namespace crossray
