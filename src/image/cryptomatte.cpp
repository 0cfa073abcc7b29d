#include "image/cryptomatte.hpp"

#include <array>
#include <cstdio>
#include <cstring>

#include <nlohmann/json.hpp>

#include "math/errors.hpp"

namespace crossray {
namespace {

std::uint32_t rotateLeft(std::uint32_t x, int r) { return (x << r) | (x >> (32 - r)); }

// MurmurHash3's finalization mix: every input bit affects every output bit.
std::uint32_t finalMix(std::uint32_t h) {
  h ^= h >> 16;
  h *= 0x85ebca6bu;
  h ^= h >> 13;
  h *= 0xc2b2ae35u;
  h ^= h >> 16;
  return h;
}

// Rank k's id and coverage go to layer k / 2, channels R G (even k) or B A (odd k).
constexpr int kCryptomatteLayers = kCoverageRanks / 2;
constexpr std::array<const char*, 4> kComponents{"R", "G", "B", "A"};

std::string channelName(int layer, int component) {
  char name[32];
  std::snprintf(name, sizeof name, "%.*s%02d.%s", int(kCryptomatteLayer.size()),
                kCryptomatteLayer.data(), layer, kComponents[std::size_t(component)]);
  return name;
}

std::string dump(const nlohmann::ordered_json& json) {
  return json.dump(-1, ' ', false, nlohmann::ordered_json::error_handler_t::replace);
}

}  // namespace

std::uint32_t murmurHash3_32(std::string_view key, std::uint32_t seed) {
  constexpr std::uint32_t c1 = 0xcc9e2d51u, c2 = 0x1b873593u;
  const auto* bytes = reinterpret_cast<const unsigned char*>(key.data());
  const std::size_t blocks = key.size() / 4;
  std::uint32_t h = seed;
  for (std::size_t i = 0; i < blocks; ++i) {
    // Each 4-byte block little-endian, whatever the machine's byte order.
    const unsigned char* b = bytes + 4 * i;
    std::uint32_t k = std::uint32_t(b[0]) | std::uint32_t(b[1]) << 8 | std::uint32_t(b[2]) << 16 |
                      std::uint32_t(b[3]) << 24;
    k *= c1;
    k = rotateLeft(k, 15);
    k *= c2;
    h ^= k;
    h = rotateLeft(h, 13);
    h = h * 5u + 0xe6546b64u;
  }
  const unsigned char* tail = bytes + 4 * blocks;
  std::uint32_t k = 0;
  switch (key.size() & 3u) {
    case 3: k ^= std::uint32_t(tail[2]) << 16; [[fallthrough]];
    case 2: k ^= std::uint32_t(tail[1]) << 8; [[fallthrough]];
    case 1:
      k ^= std::uint32_t(tail[0]);
      k *= c1;
      k = rotateLeft(k, 15);
      k *= c2;
      h ^= k;
  }
  h ^= std::uint32_t(key.size());
  return finalMix(h);
}

float cryptomatteFloat(std::uint32_t hash) {
  std::uint32_t exponent = (hash >> 23) & 0xffu;
  exponent = exponent < 1u ? 1u : exponent > 254u ? 254u : exponent;
  const std::uint32_t bits = (hash & 0x807fffffu) | exponent << 23;  // sign and mantissa kept
  float value;
  std::memcpy(&value, &bits, sizeof value);
  return value;
}

std::string cryptomatteHex(float id) {
  std::uint32_t bits;
  std::memcpy(&bits, &id, sizeof bits);
  char hex[9];
  std::snprintf(hex, sizeof hex, "%08x", bits);
  return hex;
}

std::string cryptomatteKey(std::string_view layer) {
  char hex[9];
  std::snprintf(hex, sizeof hex, "%08x", murmurHash3_32(layer));
  return std::string(hex, 7);
}

bool isCryptomatteChannel(std::string_view channel) {
  // CryptoObject, two digits, a dot, one of R G B A.
  return channel.size() == kCryptomatteLayer.size() + 4 &&
         channel.substr(0, kCryptomatteLayer.size()) == kCryptomatteLayer &&
         channel.substr(kCryptomatteLayer.size() + 2, 1) == "." &&
         std::string_view("RGBA").find(channel.back()) != std::string_view::npos;
}

std::string idManifest(const std::vector<std::string>& names) {
  nlohmann::ordered_json manifest = nlohmann::ordered_json::object();
  for (std::size_t i = 0; i < names.size(); ++i) manifest[std::to_string(i + 1)] = names[i];
  return dump(manifest);
}

std::vector<Attribute> cryptomatteAttributes(const std::vector<std::string>& names) {
  nlohmann::ordered_json manifest = nlohmann::ordered_json::object();
  for (const std::string& name : names) {
    manifest[name] = cryptomatteHex(cryptomatteFloat(murmurHash3_32(name)));
  }
  const std::string prefix = "cryptomatte/" + cryptomatteKey(kCryptomatteLayer) + "/";
  return {{prefix + "name", std::string(kCryptomatteLayer)},
          {prefix + "hash", std::string("MurmurHash3_32")},
          {prefix + "conversion", std::string("uint32_to_float32")},
          {prefix + "manifest", dump(manifest)}};
}

void addCryptomatteChannels(Image& image, const Frame& frame,
                            const std::vector<std::string>& names) {
  std::vector<float> ids(names.size() + 1, 0.0f);  // by object id; 0: no object
  for (std::size_t i = 0; i < names.size(); ++i) {
    ids[i + 1] = cryptomatteFloat(murmurHash3_32(names[i]));
  }
  const auto idOf = [&](std::uint32_t id) {
    if (id >= ids.size()) {
      throw InputError("object id " + std::to_string(id) + " has no name: the scene has " +
                       std::to_string(names.size()) + " objects");
    }
    return ids[id];
  };
  // Added first, then found: adding a channel may move the others.
  for (int layer = 0; layer < kCryptomatteLayers; ++layer) {
    for (int c = 0; c < 4; ++c) image.addChannel(channelName(layer, c));
  }
  std::array<std::vector<float>*, kCoverageRanks * 2> channels{};
  for (int layer = 0; layer < kCryptomatteLayers; ++layer) {
    for (int c = 0; c < 4; ++c) {
      channels[std::size_t(4 * layer + c)] = &image.findChannel(channelName(layer, c))->values;
    }
  }
  const PixelWindow& w = frame.window;
  const bool ranked = !frame.coverage.empty();
  for (int y = w.y0; y < w.y1; ++y) {
    for (int x = w.x0; x < w.x1; ++x) {
      const std::size_t i = frame.index(x, y);
      std::array<IdCoverage, kCoverageRanks> ranks{};
      if (ranked) {
        for (int k = 0; k < kCoverageRanks; ++k) {
          ranks[std::size_t(k)] = frame.coverage[i * std::size_t(kCoverageRanks) + std::size_t(k)];
        }
      } else if (frame.objectId[i] != 0) {
        ranks[0] = {frame.objectId[i], 1.0f};
      }
      for (int k = 0; k < kCoverageRanks; ++k) {
        const IdCoverage& r = ranks[std::size_t(k)];
        (*channels[std::size_t(2 * k)])[i] = r.id == 0 ? 0.0f : idOf(r.id);
        (*channels[std::size_t(2 * k + 1)])[i] = r.coverage;
      }
    }
  }
}

}  // namespace crossray
