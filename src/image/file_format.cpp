#include "image/file_format.hpp"

#include <algorithm>
#include <array>
#include <cstring>
#include <fstream>
#include <map>
#include <vector>

#include "math/errors.hpp"
#include "math/input_files.hpp"

namespace crossray {
namespace {

std::uint32_t be32(const std::uint8_t* p) {
  return (std::uint32_t{p[0]} << 24) | (std::uint32_t{p[1]} << 16) | (std::uint32_t{p[2]} << 8) |
         std::uint32_t{p[3]};
}

std::uint16_t be16(const std::uint8_t* p) {
  return static_cast<std::uint16_t>((p[0] << 8) | p[1]);
}

bool startsWith(std::span<const std::uint8_t> bytes, std::string_view prefix) {
  return bytes.size() >= prefix.size() &&
         std::memcmp(bytes.data(), prefix.data(), prefix.size()) == 0;
}

[[noreturn]] void fail(const std::string& path, const std::string& why) {
  throw InputError(path + ": " + why);
}

DeclaredSize pngSize(const std::string& path, std::ifstream& in) {
  // Signature (8), then IHDR must come first: length (4), "IHDR", width, height, bit
  // depth, colour type.
  std::array<std::uint8_t, 26> head{};
  in.read(reinterpret_cast<char*>(head.data()), head.size());
  if (in.gcount() != static_cast<std::streamsize>(head.size()) ||
      std::memcmp(head.data() + 12, "IHDR", 4) != 0) {
    fail(path, "PNG header is truncated or does not start with IHDR");
  }
  static constexpr std::uint64_t kChannels[7] = {1, 0, 3, 4, 2, 0, 4};  // by colour type
  const std::uint8_t colourType = head[25];
  // Palette images may expand to 4 channels with a tRNS chunk: count the worst case.
  const std::uint64_t channels = colourType < 7 ? kChannels[colourType] : 0;
  if (channels == 0) fail(path, "PNG colour type " + std::to_string(colourType) + " is invalid");
  return {be32(head.data() + 16), be32(head.data() + 20), channels};
}

int skipFill(std::ifstream& in) {
  int byte = in.get();
  while (in && byte == 0xFF) byte = in.get();
  return byte;
}

DeclaredSize jpegSize(const std::string& path, std::ifstream& in) {
  // Walk the marker segments up to the first scan (SOS): the frame header (SOFn) gives
  // the size, APP2 "ICC_PROFILE" segments carry the profile in numbered chunks.
  std::uint8_t soi[2];
  in.read(reinterpret_cast<char*>(soi), 2);
  DeclaredSize size;
  bool haveFrame = false;
  std::map<int, std::vector<std::uint8_t>> iccChunks;
  int iccChunkCount = -1;
  std::vector<std::uint8_t> segment;
  while (true) {
    // Like libjpeg's next_marker(): skip stray bytes up to an 0xFF, then fill bytes; a
    // stuffed 0xFF00 is not a marker either.
    int byte = in.get();
    while (in && (byte != 0xFF || (byte = skipFill(in)) == 0x00)) byte = in.get();
    if (!in) break;  // end of file before a scan
    const int marker = byte;
    if (marker == 0xD8 || marker == 0x01 || (marker >= 0xD0 && marker <= 0xD7)) continue;
    if (marker == 0xD9) break;  // EOI
    std::uint8_t lengthBytes[2];
    in.read(reinterpret_cast<char*>(lengthBytes), 2);
    const std::uint16_t length = be16(lengthBytes);
    if (!in || length < 2) fail(path, "JPEG segment length is truncated or below 2");
    segment.resize(length - 2u);
    in.read(reinterpret_cast<char*>(segment.data()), static_cast<std::streamsize>(segment.size()));
    if (in.gcount() != static_cast<std::streamsize>(segment.size())) {
      fail(path, "JPEG segment is truncated");
    }
    const bool isFrame = marker >= 0xC0 && marker <= 0xCF && marker != 0xC4 && marker != 0xC8 &&
                         marker != 0xCC;
    if (isFrame) {
      if (segment.size() < 6) fail(path, "JPEG frame header is truncated");
      size = {be16(segment.data() + 3), be16(segment.data() + 1), segment[5]};
      haveFrame = true;
    } else if (marker == 0xE2 && startsWith(segment, std::string_view("ICC_PROFILE\0", 12))) {
      if (segment.size() < 14) fail(path, "JPEG ICC profile chunk is truncated");
      const int sequence = segment[12];
      const int count = segment[13];
      // The chunks must agree on their count and number 1..count once each; OIIO 2.4 copies
      // them to offsets it trusts, so a gap or a duplicate is rejected here.
      if (count == 0 || sequence == 0 || sequence > count ||
          (iccChunkCount >= 0 && count != iccChunkCount) || iccChunks.count(sequence) != 0) {
        fail(path, "JPEG ICC profile chunks are inconsistent (chunk " + std::to_string(sequence) +
                       " of " + std::to_string(count) + ")");
      }
      iccChunkCount = count;
      iccChunks[sequence].assign(segment.begin() + 14, segment.end());
    } else if (marker == 0xED && startsWith(segment, "Photoshop 3.0")) {
      // OIIO 2.4 finds IPTC data at fixed offsets ("Photoshop 3.0\0", "8BIM", resource
      // 0x0404, 4 bytes, a 16-bit size, then the records) and trusts that size, reading
      // past the segment when it is too large (corrupt-iptc-8011.jpg).
      if (segment.size() < 26) fail(path, "JPEG Photoshop (IPTC) segment is truncated");
      const bool iptc = std::memcmp(segment.data() + 14, "8BIM", 4) == 0 &&
                        be16(segment.data() + 18) == 0x0404;
      if (iptc && 26u + be16(segment.data() + 24) > segment.size()) {
        fail(path, "JPEG IPTC block declares " + std::to_string(be16(segment.data() + 24)) +
                       " bytes but its segment holds " + std::to_string(segment.size() - 26));
      }
    } else if (marker == 0xDA) {
      break;  // entropy-coded data follows; every header segment has been seen
    }
  }
  if (!haveFrame) fail(path, "JPEG has no frame header before its first scan");
  if (iccChunkCount >= 0) {
    if (static_cast<int>(iccChunks.size()) != iccChunkCount) {
      fail(path, "JPEG ICC profile is missing chunks");
    }
    std::vector<std::uint8_t> profile;
    for (const auto& [sequence, bytes] : iccChunks) {
      profile.insert(profile.end(), bytes.begin(), bytes.end());
    }
    const std::string problem = iccProfileProblem(profile);
    if (!problem.empty()) fail(path, "corrupt ICC profile: " + problem);
  }
  return size;
}

}  // namespace

std::string_view oiioFormatName(ImageFileFormat format) {
  switch (format) {
    case ImageFileFormat::OpenExr: return "openexr";
    case ImageFileFormat::Png: return "png";
    case ImageFileFormat::Jpeg: return "jpeg";
    case ImageFileFormat::Hdr: return "hdr";
    case ImageFileFormat::Unknown: break;
  }
  return {};
}

ImageFileFormat sniffImageFormat(std::span<const std::uint8_t> head) {
  if (startsWith(head, "\x76\x2f\x31\x01")) return ImageFileFormat::OpenExr;
  if (startsWith(head, "\x89PNG\r\n\x1a\n")) return ImageFileFormat::Png;
  if (startsWith(head, "\xff\xd8\xff")) return ImageFileFormat::Jpeg;
  if (startsWith(head, "#?RADIANCE") || startsWith(head, "#?RGBE")) return ImageFileFormat::Hdr;
  return ImageFileFormat::Unknown;
}

DeclaredSize precheckHeader(const std::string& path, ImageFileFormat format) {
  if (format != ImageFileFormat::Png && format != ImageFileFormat::Jpeg) return {};
  requireRegularFile(path, path);
  std::ifstream in(path, std::ios::binary);
  if (!in) fail(path, "cannot open");
  return format == ImageFileFormat::Png ? pngSize(path, in) : jpegSize(path, in);
}

std::string iccProfileProblem(std::span<const std::uint8_t> profile) {
  // ICC.1:2010 section 7: a 128-byte header, a tag count, then 12-byte entries (signature,
  // offset, size) whose offsets count from the start of the profile. 64-bit sums: a crafted
  // offset near 2^32 must not wrap around.
  const std::uint64_t length = profile.size();
  if (length < 132) return "shorter than its 132-byte header";
  const std::uint8_t* p = profile.data();
  if (std::memcmp(p + 36, "acsp", 4) != 0) return "bad magic number";
  if (be32(p) != length) {
    return "declares " + std::to_string(be32(p)) + " bytes but holds " + std::to_string(length);
  }
  const std::uint64_t tags = be32(p + 128);
  if (132 + 12 * tags > length) return "tag table runs past the end";
  for (std::uint64_t i = 0; i < tags; ++i) {
    const std::uint8_t* entry = p + 132 + 12 * i;
    const std::string signature(reinterpret_cast<const char*>(entry), 4);
    const std::uint64_t offset = be32(entry + 4);
    const std::uint64_t size = be32(entry + 8);
    if (offset + std::max<std::uint64_t>(size, 4) > length) {
      return "tag '" + signature + "' lies outside the profile";
    }
    const std::string_view type(reinterpret_cast<const char*>(p + offset), 4);
    // OIIO reads the text of these types as (size - 8) and (size - 12) bytes.
    if (type == "text" && size < 8) return "text tag '" + signature + "' is too short";
    if (type == "desc" && size < 12) return "desc tag '" + signature + "' is too short";
    if (type == "mluc") {
      // Header: "mluc", 4 reserved bytes, record count, record size; then the records
      // (language, country, string length, string offset from the tag start).
      if (offset + 16 > length) return "mluc tag '" + signature + "' is truncated";
      const std::uint64_t records = be32(p + offset + 8);
      if (be32(p + offset + 12) != 12) continue;  // OIIO stops at a foreign record size
      if (offset + 16 + 12 * records > length) {
        return "mluc tag '" + signature + "' has records past the end";
      }
      for (std::uint64_t r = 0; r < records; ++r) {
        const std::uint8_t* record = p + offset + 16 + 12 * r;
        const std::uint64_t textLength = be32(record + 4);
        const std::uint64_t textOffset = be32(record + 8);
        if (offset + textOffset + textLength > length) {
          return "mluc tag '" + signature + "' has a string outside the profile";
        }
      }
    }
  }
  return {};
}

}  // namespace crossray
