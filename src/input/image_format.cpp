#include "input/image_format.hpp"

#include <map>
#include <vector>

#include "input/image_format_detail.hpp"

namespace crossray {
namespace format_detail {
namespace {

// ---------------------------------------------------------------------------------------------
// Formats recognized only to be refused by name.

std::string_view refusedFormat(Span b) {
  if (startsWith(b, "GIF")) return "GIF";  // GIF87a, GIF89a, and damaged versions
  if (startsWith(b, "RIFF") && startsWith(b, "WEBP", 8)) return "WebP";
  if (startsWith(b, "8BPS")) return "Photoshop PSD";
  if (startsWith(b, "DDS ")) return "DDS";
  if (startsWith(b, "\xff\x0a") ||
      startsWith(b, std::string_view("\0\0\0\x0cJXL \r\n\x87\n", 12))) {
    return "JPEG XL";
  }
  if (startsWith(b, std::string_view("\0\0\0\x0cjP  ", 8)) || startsWith(b, "\xff\x4f\xff\x51")) {
    return "JPEG 2000";
  }
  if (startsWith(b, "ftypheic", 4) || startsWith(b, "ftypheix", 4) ||
      startsWith(b, "ftypmif1", 4) || startsWith(b, "ftypavif", 4)) {
    return "HEIF/AVIF";
  }
  // (A cursor's 00 00 02 00 is also how most TGA files start, so it is left to the TGA check.)
  if (startsWith(b, std::string_view("\0\0\1\0", 4))) return "ICO";
  if (startsWith(b, "\x01\xda")) return "SGI";
  if (startsWith(b, "SDPX") || startsWith(b, "XPDS")) return "DPX";
  if (startsWith(b, "\x80\x2a\x5f\xd7") || startsWith(b, "\xd7\x5f\x2a\x80")) return "Cineon";
  if (startsWith(b, "SIMPLE")) return "FITS";
  if (b.size() >= 3 && b[0] == 'P' && b[1] >= '1' && b[1] <= '7' &&
      (b[2] == ' ' || b[2] == '\n' || b[2] == '\r' || b[2] == '\t')) {
    return "PNM";
  }
  if (startsWith(b, "FORM")) return "IFF";
  if (startsWith(b, "Ptex")) return "Ptex";
  if (startsWith(b, "\x53\x80\xf6\x34")) return "Softimage PIC";
  if (startsWith(b, "\xab\x67\x08\x2f") || startsWith(b, "\x2f\x08\x67\xab")) return "Z-file";
  if (startsWith(b, "\xabKTX")) return "KTX";
  if (startsWith(b, "qoif")) return "QOI";
  if (startsWith(b, "%PDF")) return "PDF";
  return {};
}

bool looksLikeText(Span b) {
  const std::size_t n = std::min<std::size_t>(b.size(), 512);
  for (std::size_t i = 0; i < n; ++i) {
    const std::uint8_t c = b[i];
    if (c < 0x20 && c != '\n' && c != '\r' && c != '\t') return false;
    if (c == 0x7f) return false;
  }
  return n > 0;
}

// ---------------------------------------------------------------------------------------------
// PNG (ISO/IEC 15948): signature, IHDR first, chunks of length, type, data, CRC.

CheckedImageBytes checkPng(Span b, const std::string& label, ImageMetadata metadata) {
  CheckedImageBytes out;
  out.format = ImageFileFormat::Png;
  const bool strip = metadata == ImageMetadata::Strip;
  if (strip) out.rewritten.assign(b.begin(), b.begin() + 8);
  std::uint64_t at = 8;
  bool sawIend = false;
  bool transparency = false;
  std::uint8_t colourType = 0;
  while (!sawIend) {
    if (!inside(b, at, 8)) fail(label, "PNG ends without an IEND chunk (truncated)");
    const std::uint64_t length = be32(b, at);
    const std::string type(reinterpret_cast<const char*>(b.data() + at + 4), 4);
    const bool letters = std::all_of(type.begin(), type.end(), [](char c) {
      return (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z');
    });
    if (!letters) {
      fail(label, "PNG chunk type " + hexBytes(b.subspan(at + 4, 4), 4) + " is invalid");
    }
    if (length > 0x7fffffffu || !inside(b, at + 8, length + 4)) {
      fail(label, "PNG chunk '" + type + "' runs past the end of the file (truncated)");
    }
    const bool first = at == 8;
    if (first != (type == "IHDR")) fail(label, "PNG does not start with a single IHDR chunk");
    if (type == "IHDR") {
      if (length != 13) fail(label, "PNG IHDR chunk has length " + std::to_string(length));
      const std::uint64_t width = be32(b, at + 8);
      const std::uint64_t height = be32(b, at + 12);
      const std::uint8_t depth = b[at + 16];
      colourType = b[at + 17];
      // Allowed bit depths per colour type (ISO/IEC 15948 Table 11.1).
      const bool lowDepth = depth == 1 || depth == 2 || depth == 4 || depth == 8;
      const bool valid =
          (colourType == 0 && (lowDepth || depth == 16)) || (colourType == 3 && lowDepth) ||
          ((colourType == 2 || colourType == 4 || colourType == 6) && (depth == 8 || depth == 16));
      if (!valid) {
        fail(label, "PNG colour type " + std::to_string(colourType) + " with bit depth " +
                        std::to_string(depth) + " is invalid");
      }
      if (b[at + 18] != 0 || b[at + 19] != 0 || b[at + 20] > 1) {
        fail(label, "PNG IHDR declares an unknown compression, filter or interlace method");
      }
      if (width == 0 || height == 0 || width > 0x7fffffffu || height > 0x7fffffffu) {
        fail(label,
             "PNG declares a size of " + std::to_string(width) + " x " + std::to_string(height));
      }
      out.width = width;
      out.height = height;
    }
    const bool keep =
        type == "IHDR" || type == "PLTE" || type == "tRNS" || type == "IDAT" || type == "IEND";
    if (!keep && type[0] >= 'A' && type[0] <= 'Z') {
      fail(label, "PNG has an unknown critical chunk '" + type + "'");
    }
    if (type == "tRNS") transparency = true;
    if (type == "IEND") sawIend = true;
    if (keep && strip)
      out.rewritten.insert(out.rewritten.end(), b.begin() + static_cast<std::ptrdiff_t>(at),
                           b.begin() + static_cast<std::ptrdiff_t>(at + 12 + length));
    at += 12 + length;
  }
  static constexpr std::uint64_t kChannels[7] = {1, 0, 3, 3, 2, 0, 4};
  const bool addsAlpha = transparency && colourType != 4 && colourType != 6;
  out.channels = kChannels[colourType] + (addsAlpha ? 1 : 0);
  return out;
}

// ---------------------------------------------------------------------------------------------
// JPEG (ITU-T T.81 Annex B): marker segments; after each scan header (SOS) entropy-coded
// data, in which a 0xFF byte is followed by 0x00 (a stuffed data byte), a restart marker
// D0-D7, or the next marker. Progressive files have several scans with tables between them,
// and libjpeg reads every one of them inside OIIO's open(), so metadata is removed wherever
// it sits; anything after EOI is dropped.

// With ImageMetadata::Keep the bytes stay as they are: the checks below still run, and the
// metadata libjpeg saves for OIIO (the segments before the first scan) is validated by
// JpegMetadata instead of being removed.

// APP2 "ICC_PROFILE" chunks and APP13 IPTC blocks, as OIIO 2.4.7 reads them.
class JpegMetadata {
 public:
  explicit JpegMetadata(const std::string& label) : label_(label) {}

  void add(std::uint8_t marker, Span segment) {
    if (marker == 0xe2 && startsWith(segment, std::string_view("ICC_PROFILE\0", 12))) {
      if (segment.size() < 14) fail(label_, "JPEG ICC profile chunk is truncated");
      const int sequence = segment[12];
      const int count = segment[13];
      // The chunks must agree on their count and number 1..count once each; OIIO 2.4 copies
      // them to offsets it trusts, so a gap or a duplicate is rejected here.
      if (count == 0 || sequence == 0 || sequence > count ||
          (iccChunkCount_ >= 0 && count != iccChunkCount_) || iccChunks_.count(sequence) != 0) {
        fail(label_, "JPEG ICC profile chunks are inconsistent (chunk " + std::to_string(sequence) +
                         " of " + std::to_string(count) + ")");
      }
      iccChunkCount_ = count;
      iccChunks_[sequence].assign(segment.begin() + 14, segment.end());
    } else if (marker == 0xed && startsWith(segment, "Photoshop 3.0")) {
      // OIIO 2.4 finds IPTC data at fixed offsets ("Photoshop 3.0\0", "8BIM", resource
      // 0x0404, 4 bytes, a 16-bit size, then the records) and trusts that size, reading
      // past the segment when it is too large (corrupt-iptc-8011.jpg).
      if (segment.size() < 26) fail(label_, "JPEG Photoshop (IPTC) segment is truncated");
      const bool iptc = startsWith(segment, "8BIM", 14) && be16(segment, 18) == 0x0404;
      if (iptc && 26u + be16(segment, 24) > segment.size()) {
        fail(label_, "JPEG IPTC block declares " + std::to_string(be16(segment, 24)) +
                         " bytes but its segment holds " + std::to_string(segment.size() - 26));
      }
    }
  }

  // At the first scan: every chunk of the ICC profile is there, and the profile is sound.
  void finish() const {
    if (iccChunkCount_ < 0) return;
    if (static_cast<int>(iccChunks_.size()) != iccChunkCount_) {
      fail(label_, "JPEG ICC profile is missing chunks");
    }
    std::vector<std::uint8_t> profile;
    for (const auto& [sequence, chunk] : iccChunks_) {
      profile.insert(profile.end(), chunk.begin(), chunk.end());
    }
    const std::string problem = iccProfileProblem(profile);
    if (!problem.empty()) fail(label_, "corrupt ICC profile: " + problem);
  }

 private:
  const std::string& label_;
  std::map<int, std::vector<std::uint8_t>> iccChunks_;
  int iccChunkCount_ = -1;
};

CheckedImageBytes checkJpeg(Span b, const std::string& label, ImageMetadata metadata) {
  CheckedImageBytes out;
  out.format = ImageFileFormat::Jpeg;
  const bool strip = metadata == ImageMetadata::Strip;
  if (strip) out.rewritten = {0xff, 0xd8};
  JpegMetadata kept(label);
  std::uint64_t at = 2;
  bool haveFrame = false;
  bool inScan = false;  // inside entropy-coded data
  auto copy = [&](std::uint64_t from, std::uint64_t to) {
    if (!strip) return;
    out.rewritten.insert(out.rewritten.end(), b.begin() + static_cast<std::ptrdiff_t>(from),
                         b.begin() + static_cast<std::ptrdiff_t>(to));
  };
  while (true) {
    // Up to the next 0xFF: entropy-coded data is kept, stray bytes between segments are not
    // (libjpeg skips them too, with a warning).
    const std::uint64_t dataStart = at;
    while (at < b.size() && b[at] != 0xff) ++at;
    if (inScan) copy(dataStart, at);
    if (at >= b.size()) {
      if (!inScan) fail(label, "JPEG ends before its first scan");
      return out;  // no EOI: libjpeg reports the truncation
    }
    while (at < b.size() && b[at] == 0xff) ++at;  // fill bytes
    if (at >= b.size()) return out;
    const std::uint8_t marker = b[at++];
    if (marker == 0x00 || (marker >= 0xd0 && marker <= 0xd7)) {
      if (inScan) copy(at - 2, at);  // a stuffed 0xFF or a restart marker
      continue;
    }
    if (marker == 0x01 || marker == 0xd8) continue;  // TEM, a stray SOI: no segment follows
    if (marker == 0xd9) {
      if (!inScan) fail(label, "JPEG ends before its first scan");
      copy(at - 2, at);
      return out;
    }
    const bool truncated = !inside(b, at, 2) || be16(b, at) < 2 || !inside(b, at, be16(b, at));
    if (truncated && inScan) return out;  // a damaged tail: libjpeg reports the missing data
    if (truncated) fail(label, "JPEG segment is truncated");
    const std::uint16_t length = be16(b, at);
    const Span segment = b.subspan(at + 2, length - 2u);
    const std::uint64_t start = at - 2;  // one 0xFF and the marker
    at += length;
    bool keep = false;
    const bool isFrame =
        marker >= 0xc0 && marker <= 0xcf && marker != 0xc4 && marker != 0xc8 && marker != 0xcc;
    if (isFrame) {
      if (haveFrame) fail(label, "JPEG has two frame headers");
      // Baseline, extended, progressive, and their arithmetic-coded forms; lossless and
      // hierarchical frames are not decoded by libjpeg.
      if (marker != 0xc0 && marker != 0xc1 && marker != 0xc2 && marker != 0xc9 && marker != 0xca) {
        fail(label, "JPEG frame type SOF" + std::to_string(marker - 0xc0) +
                        " (lossless or hierarchical) is not supported");
      }
      if (segment.size() < 6) fail(label, "JPEG frame header is truncated");
      const std::uint8_t components = segment[5];
      if (segment.size() < 6u + 3u * components) fail(label, "JPEG frame header is truncated");
      if (segment[0] != 8) {
        fail(label, "JPEG sample precision " + std::to_string(segment[0]) + " is not supported");
      }
      if (components != 1 && components != 3 && components != 4) {
        fail(label, "JPEG has " + std::to_string(components) + " components");
      }
      out.height = be16(segment, 1);
      out.width = be16(segment, 3);
      out.channels = components;
      if (out.width == 0 || out.height == 0) {
        fail(label, "JPEG declares a size of " + std::to_string(out.width) + " x " +
                        std::to_string(out.height));
      }
      haveFrame = true;
      keep = true;
    } else if (marker == 0xda) {
      if (!haveFrame) fail(label, "JPEG scan comes before its frame header");
      if (!strip && !inScan) kept.finish();
      keep = true;
      inScan = true;
    } else if (marker == 0xdb || marker == 0xc4 || marker == 0xcc || marker == 0xdd ||
               marker == 0xdc) {
      keep = true;  // quantization, Huffman and arithmetic tables, restart interval, line count
    } else if (marker == 0xe0) {
      keep = startsWith(segment, std::string_view("JFIF\0", 5)) ||
             startsWith(segment, std::string_view("JFXX\0", 5));
    } else if (marker == 0xee) {
      keep = startsWith(segment, "Adobe");  // tells libjpeg how the colour was transformed
    }
    if (!strip && !inScan) kept.add(marker, segment);
    if (keep) copy(start, at);
  }
}

// ---------------------------------------------------------------------------------------------
// OpenEXR: magic, a version word (flags: 0x200 tiled, 0x800 deep, 0x1000 multi-part), then
// headers of attributes (name, type name, 32-bit size, value) each ended by an empty name;
// a multi-part file ends its list of headers with one more empty name.

struct ExrPart {
  std::uint64_t width = 0;
  std::uint64_t height = 0;
  std::uint64_t channels = 0;
  std::uint64_t tileWidth = 0;
  std::uint64_t tileHeight = 0;
};

CheckedImageBytes checkExr(Span b, const std::string& label, const ImageLimits& limits) {
  CheckedImageBytes out;
  out.format = ImageFileFormat::OpenExr;
  if (b.size() < 8) fail(label, "OpenEXR header is truncated");
  const std::uint32_t version = le32(b, 4);
  if (version & 0x800) fail(label, "deep images are not supported");
  const bool multipart = (version & 0x1000) != 0;
  std::uint64_t at = 8;
  auto readString = [&](const char* what) {
    const std::uint64_t start = at;
    while (at < b.size() && b[at] != 0 && at - start < 256) ++at;
    if (at >= b.size() || b[at] != 0) {
      fail(label, std::string("OpenEXR header ") + what + " is truncated");
    }
    std::string text(reinterpret_cast<const char*>(b.data() + start), at - start);
    ++at;
    return text;
  };
  std::vector<ExrPart> parts;
  while (true) {
    if (at >= b.size()) fail(label, "OpenEXR header is truncated");
    if (b[at] == 0) {  // an empty name: the end of the list of headers (multi-part)
      if (!multipart || parts.empty()) fail(label, "OpenEXR header is empty");
      break;
    }
    ExrPart part;
    bool haveWindow = false;
    while (true) {
      const std::string name = readString("attribute name");
      if (name.empty()) break;
      const std::string type = readString("attribute type");
      if (!inside(b, at, 4)) fail(label, "OpenEXR attribute '" + name + "' is truncated");
      const std::uint64_t size = le32(b, at);
      at += 4;
      if (size > 0x7fffffffu || !inside(b, at, size)) {
        fail(label, "OpenEXR attribute '" + name + "' runs past the end of the file");
      }
      if (name == "dataWindow" && type == "box2i" && size == 16) {
        const auto xMin = static_cast<std::int32_t>(le32(b, at));
        const auto yMin = static_cast<std::int32_t>(le32(b, at + 4));
        const auto xMax = static_cast<std::int32_t>(le32(b, at + 8));
        const auto yMax = static_cast<std::int32_t>(le32(b, at + 12));
        if (xMax < xMin || yMax < yMin) fail(label, "OpenEXR data window is empty");
        part.width = static_cast<std::uint64_t>(std::int64_t{xMax} - xMin + 1);
        part.height = static_cast<std::uint64_t>(std::int64_t{yMax} - yMin + 1);
        haveWindow = true;
      } else if (name == "tiles" && type == "tiledesc" && size == 9) {
        part.tileWidth = le32(b, at);
        part.tileHeight = le32(b, at + 4);
      } else if (name == "channels" && type == "chlist") {
        // name, pixel type (4), pLinear and reserved (4), x and y sampling (4 each).
        std::uint64_t c = at;
        const std::uint64_t end = at + size;
        while (c < end && b[c] != 0) {
          while (c < end && b[c] != 0) ++c;
          c += 1 + 16;
          if (c > end) fail(label, "OpenEXR channel list is truncated");
          ++part.channels;
        }
      }
      at += size;
    }
    if (!haveWindow) fail(label, "OpenEXR header has no data window");
    parts.push_back(part);
    if (!multipart) break;
  }
  for (std::size_t k = 0; k < parts.size(); ++k) {
    const ExrPart& p = parts[k];
    const std::string what =
        parts.size() == 1 ? "OpenEXR header" : "OpenEXR part " + std::to_string(k);
    checkDeclaredSize(label, what.c_str(), p.width, p.height,
                      std::max<std::uint64_t>(p.channels, 4), sizeof(float), limits);
    if (p.tileWidth != 0 || p.tileHeight != 0) {
      checkDeclaredSize(label, (what + " tile").c_str(), p.tileWidth, p.tileHeight,
                        std::max<std::uint64_t>(p.channels, 1), sizeof(float), limits);
    }
  }
  out.width = parts[0].width;
  out.height = parts[0].height;
  out.channels = parts[0].channels;
  return out;
}

// ---------------------------------------------------------------------------------------------
// Radiance HDR: "#?RADIANCE" or "#?RGBE", header lines up to a blank one, then the
// resolution line ("-Y 512 +X 768" for the standard orientation).

CheckedImageBytes checkHdr(Span b, const std::string& label) {
  CheckedImageBytes out;
  out.format = ImageFileFormat::Hdr;
  constexpr std::uint64_t kMaxHeader = 64 * 1024;
  std::uint64_t at = 0;
  bool blank = false;
  while (!blank) {
    std::uint64_t end = at;
    while (end < b.size() && end < kMaxHeader && b[end] != '\n') ++end;
    if (end >= b.size() || end >= kMaxHeader) fail(label, "Radiance HDR header does not end");
    blank = end == at;
    at = end + 1;
  }
  std::uint64_t end = at;
  while (end < b.size() && end - at < 64 && b[end] != '\n') ++end;
  const std::string line(reinterpret_cast<const char*>(b.data() + at), end - at);
  // Exactly two signed axes and their sizes: "-Y 512 +X 768".
  std::string t[4];
  std::size_t p = 0;
  for (std::string& token : t) {
    while (p < line.size() && line[p] == ' ') ++p;
    const std::size_t s = p;
    while (p < line.size() && line[p] != ' ') ++p;
    token = line.substr(s, p - s);
  }
  auto isAxis = [](const std::string& s) {
    return s.size() == 2 && (s[0] == '-' || s[0] == '+') && (s[1] == 'X' || s[1] == 'Y');
  };
  auto number = [](const std::string& s, std::uint64_t& n) {
    if (s.empty() || s.size() > 9) return false;
    n = 0;
    for (char c : s) {
      if (c < '0' || c > '9') return false;
      n = n * 10 + static_cast<unsigned>(c - '0');
    }
    return true;
  };
  std::uint64_t n1 = 0;
  std::uint64_t n2 = 0;
  if (!isAxis(t[0]) || !number(t[1], n1) || !isAxis(t[2]) || !number(t[3], n2) ||
      t[0][1] == t[2][1]) {
    fail(label, "Radiance HDR resolution line '" + line + "' is malformed");
  }
  out.width = t[0][1] == 'X' ? n1 : n2;
  out.height = t[0][1] == 'Y' ? n1 : n2;
  out.channels = 3;
  if (out.width == 0 || out.height == 0) {
    fail(label, "Radiance HDR declares a size of " + std::to_string(out.width) + " x " +
                    std::to_string(out.height));
  }
  return out;
}

CheckedImageBytes identify(Span b, const std::string& label, const ImageLimits& limits,
                           ImageMetadata metadata) {
  if (b.empty()) fail(label, "is empty");
  if (startsWith(b, "\x89PNG\r\n\x1a\n")) return checkPng(b, label, metadata);
  if (startsWith(b, "\xff\xd8\xff")) return checkJpeg(b, label, metadata);
  if (startsWith(b, "\x76\x2f\x31\x01")) return checkExr(b, label, limits);
  if (startsWith(b, "#?RADIANCE") || startsWith(b, "#?RGBE")) return checkHdr(b, label);
  if (startsWith(b, std::string_view("II*\0", 4)) || startsWith(b, std::string_view("MM\0*", 4)) ||
      startsWith(b, std::string_view("II+\0", 4)) || startsWith(b, std::string_view("MM\0+", 4))) {
    return checkTiff(b, label, limits);
  }
  if (startsWith(b, "BM")) return checkBmp(b, label);
  if (const std::string_view name = refusedFormat(b); !name.empty()) {
    fail(label, std::string(name) + " is not a supported image format (accepted: " +
                    std::string(kReadableImageFormats) + ")");
  }
  if (looksLikeTga(b)) return checkTga(b, label);
  if (looksLikeText(b)) {
    fail(label,
         "is a text file, not an image (accepted: " + std::string(kReadableImageFormats) + ")");
  }
  fail(label, "is not an image in a supported format (first bytes " + hexBytes(b, 8) +
                  "; accepted: " + std::string(kReadableImageFormats) + ")");
}

}  // namespace
}  // namespace format_detail

// ICC profiles (ICC.1:2010 section 7): a 128-byte header, a tag count, 12-byte entries
// (signature, offset, size) with offsets from the profile's start. 64-bit sums: a crafted
// offset near 2^32 must not wrap around.
std::string iccProfileProblem(std::span<const std::uint8_t> p) {
  using byte_reader::be32;
  using byte_reader::startsWith;
  const std::uint64_t length = p.size();
  if (length < 132) return "shorter than its 132-byte header";
  if (!startsWith(p, "acsp", 36)) return "bad magic number";
  if (be32(p, 0) != length) {
    return "declares " + std::to_string(be32(p, 0)) + " bytes but holds " + std::to_string(length);
  }
  const std::uint64_t tags = be32(p, 128);
  if (132 + 12 * tags > length) return "tag table runs past the end";
  for (std::uint64_t i = 0; i < tags; ++i) {
    const std::uint64_t entry = 132 + 12 * i;
    const std::string signature(reinterpret_cast<const char*>(p.data() + entry), 4);
    const std::uint64_t offset = be32(p, entry + 4);
    const std::uint64_t size = be32(p, entry + 8);
    if (offset + std::max<std::uint64_t>(size, 4) > length) {
      return "tag '" + signature + "' lies outside the profile";
    }
    const std::string_view type(reinterpret_cast<const char*>(p.data() + offset), 4);
    // OIIO reads the text of these types as (size - 8) and (size - 12) bytes.
    if (type == "text" && size < 8) return "text tag '" + signature + "' is too short";
    if (type == "desc" && size < 12) return "desc tag '" + signature + "' is too short";
    if (type == "mluc") {
      // "mluc", 4 reserved bytes, record count, record size, then records (language,
      // country, string length, string offset from the tag's start).
      if (offset + 16 > length) return "mluc tag '" + signature + "' is truncated";
      const std::uint64_t records = be32(p, offset + 8);
      if (be32(p, offset + 12) != 12) continue;  // OIIO stops at a foreign record size
      if (offset + 16 + 12 * records > length) {
        return "mluc tag '" + signature + "' has records past the end";
      }
      for (std::uint64_t r = 0; r < records; ++r) {
        const std::uint64_t record = offset + 16 + 12 * r;
        if (offset + be32(p, record + 8) + std::uint64_t{be32(p, record + 4)} > length) {
          return "mluc tag '" + signature + "' has a string outside the profile";
        }
      }
    }
  }
  return {};
}

// Each factor is bounded before the products, so none overflows 64 bits.
void checkDeclaredSize(const std::string& label, const char* what, std::uint64_t width,
                       std::uint64_t height, std::uint64_t channels, std::uint64_t bytesPerValue,
                       const ImageLimits& limits) {
  const auto maxSide = static_cast<std::uint64_t>(std::max(limits.maxDimension, 0));
  if (width == 0 || height == 0 || channels == 0) {
    throw InputError(label + ": " + what + " declares an empty size (" + std::to_string(width) +
                     " x " + std::to_string(height) + " x " + std::to_string(channels) +
                     " channels)");
  }
  if (width > maxSide || height > maxSide) {
    throw InputError(label + ": " + what + " declares " + std::to_string(width) + " x " +
                     std::to_string(height) + ", over the limit of " + std::to_string(maxSide) +
                     " per side");
  }
  constexpr std::uint64_t kMaxChannels = 1024;
  if (channels > kMaxChannels) {
    throw InputError(label + ": " + what + " declares " + std::to_string(channels) +
                     " channels, over the limit of " + std::to_string(kMaxChannels));
  }
  const std::uint64_t bytes = width * height * channels * bytesPerValue;
  if (bytes > limits.maxBytes) {
    throw InputError(label + ": " + what + " of " + std::to_string(width) + " x " +
                     std::to_string(height) + " x " + std::to_string(channels) + " needs " +
                     std::to_string(bytes) + " bytes, over the limit of " +
                     std::to_string(limits.maxBytes));
  }
}

std::string_view imageFormatName(ImageFileFormat format) {
  switch (format) {
    case ImageFileFormat::Png: return "PNG";
    case ImageFileFormat::Jpeg: return "JPEG";
    case ImageFileFormat::OpenExr: return "OpenEXR";
    case ImageFileFormat::Hdr: return "Radiance HDR";
    case ImageFileFormat::Tiff: return "TIFF";
    case ImageFileFormat::Bmp: return "BMP";
    case ImageFileFormat::Targa: return "TGA";
  }
  return {};
}

std::string_view oiioPluginName(ImageFileFormat format) {
  switch (format) {
    case ImageFileFormat::Png: return "png";
    case ImageFileFormat::Jpeg: return "jpeg";
    case ImageFileFormat::OpenExr: return "openexr";
    case ImageFileFormat::Hdr: return "hdr";
    case ImageFileFormat::Tiff: return "tiff";
    case ImageFileFormat::Bmp: return "bmp";
    case ImageFileFormat::Targa: return "targa";
  }
  return {};
}

CheckedImageBytes checkImageBytes(std::span<const std::uint8_t> b, const std::string& label,
                                  const ImageLimits& limits, ImageMetadata metadata) {
  CheckedImageBytes out = format_detail::identify(b, label, limits, metadata);
  if (out.width != 0) {
    const std::string what = std::string(imageFormatName(out.format)) + " header";
    checkDeclaredSize(label, what.c_str(), out.width, out.height,
                      std::max<std::uint64_t>(out.channels, 4), sizeof(float), limits);
  }
  return out;
}

}  // namespace crossray
