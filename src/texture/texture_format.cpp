#include "texture/texture_format.hpp"

#include <algorithm>
#include <array>
#include <cstring>
#include <map>

#include "math/errors.hpp"

namespace crossray {
namespace {

using Span = std::span<const std::uint8_t>;

constexpr std::string_view kAccepted = "PNG, JPEG, OpenEXR, Radiance HDR, TIFF, BMP, TGA";

[[noreturn]] void fail(const std::string& label, const std::string& why) {
  throw InputError(label + ": " + why);
}

bool startsWith(Span bytes, std::string_view prefix, std::size_t at = 0) {
  return at <= bytes.size() && bytes.size() - at >= prefix.size() &&
         std::memcmp(bytes.data() + at, prefix.data(), prefix.size()) == 0;
}

// Whether [offset, offset + count) lies inside `bytes` (64-bit sums: no wrap-around).
bool inside(Span bytes, std::uint64_t offset, std::uint64_t count) {
  return offset <= bytes.size() && count <= bytes.size() - offset;
}

std::uint16_t le16(Span b, std::uint64_t at) {
  return static_cast<std::uint16_t>(b[at] | (b[at + 1] << 8));
}
std::uint32_t le32(Span b, std::uint64_t at) {
  return std::uint32_t{b[at]} | (std::uint32_t{b[at + 1]} << 8) |
         (std::uint32_t{b[at + 2]} << 16) | (std::uint32_t{b[at + 3]} << 24);
}
std::uint16_t be16(Span b, std::uint64_t at) {
  return static_cast<std::uint16_t>((b[at] << 8) | b[at + 1]);
}
std::uint32_t be32(Span b, std::uint64_t at) {
  return (std::uint32_t{b[at]} << 24) | (std::uint32_t{b[at + 1]} << 16) |
         (std::uint32_t{b[at + 2]} << 8) | std::uint32_t{b[at + 3]};
}

std::string hexBytes(Span bytes, std::size_t count) {
  static const char* const kDigits = "0123456789abcdef";
  std::string out;
  for (std::size_t i = 0; i < std::min(count, bytes.size()); ++i) {
    if (i > 0) out += ' ';
    out += kDigits[bytes[i] >> 4];
    out += kDigits[bytes[i] & 15];
  }
  return out;
}

// ---------------------------------------------------------------------------------------------
// Formats recognized only to be refused by name.

std::string_view refusedFormat(Span b) {
  if (startsWith(b, "GIF")) return "GIF";  // GIF87a, GIF89a, and damaged versions
  if (startsWith(b, "RIFF") && startsWith(b, "WEBP", 8)) return "WebP";
  if (startsWith(b, "8BPS")) return "Photoshop PSD";
  if (startsWith(b, "DDS ")) return "DDS";
  if (startsWith(b, "\xff\x0a") || startsWith(b, std::string_view("\0\0\0\x0cJXL \r\n\x87\n", 12))) {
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
// ICC profiles (ICC.1:2010 section 7): a 128-byte header, a tag count, 12-byte entries
// (signature, offset, size) with offsets from the profile's start.

}  // namespace

std::string iccProfileDefect(std::span<const std::uint8_t> p) {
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

namespace {

// IPTC IIM records: 0x1C, record, dataset, 16-bit size, data. OIIO trusts each size.
std::string iptcDefect(Span b) {
  std::uint64_t at = 0;
  while (at < b.size() && b[at] == 0x1c) {
    if (!inside(b, at, 5)) return "IPTC record header is truncated";
    const std::uint16_t size = be16(b, at + 3);
    if (size & 0x8000) return "IPTC record uses an extended size";
    if (!inside(b, at + 5, size)) return "IPTC record runs past its block";
    at += 5u + size;
  }
  return {};
}

// ---------------------------------------------------------------------------------------------
// PNG (ISO/IEC 15948): signature, IHDR first, chunks of length, type, data, CRC.

CheckedImageBytes checkPng(Span b, const std::string& label) {
  CheckedImageBytes out;
  out.format = TextureFileFormat::Png;
  out.rewritten.assign(b.begin(), b.begin() + 8);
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
    if (!letters) fail(label, "PNG chunk type " + hexBytes(b.subspan(at + 4, 4), 4) + " is invalid");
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
      const bool valid = (colourType == 0 && (depth == 1 || depth == 2 || depth == 4 ||
                                              depth == 8 || depth == 16)) ||
                         (colourType == 3 && (depth == 1 || depth == 2 || depth == 4 || depth == 8)) ||
                         ((colourType == 2 || colourType == 4 || colourType == 6) &&
                          (depth == 8 || depth == 16));
      if (!valid) {
        fail(label, "PNG colour type " + std::to_string(colourType) + " with bit depth " +
                        std::to_string(depth) + " is invalid");
      }
      if (b[at + 18] != 0 || b[at + 19] != 0 || b[at + 20] > 1) {
        fail(label, "PNG IHDR declares an unknown compression, filter or interlace method");
      }
      if (width == 0 || height == 0 || width > 0x7fffffffu || height > 0x7fffffffu) {
        fail(label, "PNG declares a size of " + std::to_string(width) + " x " + std::to_string(height));
      }
      out.width = width;
      out.height = height;
    }
    const bool keep = type == "IHDR" || type == "PLTE" || type == "tRNS" || type == "IDAT" ||
                      type == "IEND";
    if (!keep && type[0] >= 'A' && type[0] <= 'Z') {
      fail(label, "PNG has an unknown critical chunk '" + type + "'");
    }
    if (type == "tRNS") transparency = true;
    if (type == "IEND") sawIend = true;
    if (keep) out.rewritten.insert(out.rewritten.end(), b.begin() + static_cast<std::ptrdiff_t>(at),
                                   b.begin() + static_cast<std::ptrdiff_t>(at + 12 + length));
    at += 12 + length;
  }
  static constexpr std::uint64_t kChannels[7] = {1, 0, 3, 3, 2, 0, 4};
  out.channels = kChannels[colourType] + (transparency && colourType != 4 && colourType != 6 ? 1 : 0);
  return out;
}

// ---------------------------------------------------------------------------------------------
// JPEG (ITU-T T.81 Annex B): marker segments; after each scan header (SOS) entropy-coded
// data, in which a 0xFF byte is followed by 0x00 (a stuffed data byte), a restart marker
// D0-D7, or the next marker. Progressive files have several scans with tables between them,
// and libjpeg reads every one of them inside OIIO's open(), so metadata is removed wherever
// it sits; anything after EOI is dropped.

CheckedImageBytes checkJpeg(Span b, const std::string& label) {
  CheckedImageBytes out;
  out.format = TextureFileFormat::Jpeg;
  out.rewritten = {0xff, 0xd8};
  std::uint64_t at = 2;
  bool haveFrame = false;
  bool inScan = false;  // inside entropy-coded data
  auto copy = [&](std::uint64_t from, std::uint64_t to) {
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
    const bool isFrame = marker >= 0xc0 && marker <= 0xcf && marker != 0xc4 && marker != 0xc8 &&
                         marker != 0xcc;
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
      keep = true;
      inScan = true;
    } else if (marker == 0xdb || marker == 0xc4 || marker == 0xcc || marker == 0xdd || marker == 0xdc) {
      keep = true;  // quantization, Huffman and arithmetic tables, restart interval, line count
    } else if (marker == 0xe0) {
      keep = startsWith(segment, std::string_view("JFIF\0", 5)) ||
             startsWith(segment, std::string_view("JFXX\0", 5));
    } else if (marker == 0xee) {
      keep = startsWith(segment, "Adobe");  // tells libjpeg how the colour was transformed
    }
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

CheckedImageBytes checkExr(Span b, const std::string& label, const TextureLimits& limits) {
  CheckedImageBytes out;
  out.format = TextureFileFormat::OpenExr;
  if (b.size() < 8) fail(label, "OpenEXR header is truncated");
  const std::uint32_t version = le32(b, 4);
  if (version & 0x800) fail(label, "deep images are not supported");
  const bool multipart = (version & 0x1000) != 0;
  std::uint64_t at = 8;
  auto readString = [&](const char* what) {
    const std::uint64_t start = at;
    while (at < b.size() && b[at] != 0 && at - start < 256) ++at;
    if (at >= b.size() || b[at] != 0) fail(label, std::string("OpenEXR header ") + what + " is truncated");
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
    const std::string what = parts.size() == 1 ? "OpenEXR header" : "OpenEXR part " + std::to_string(k);
    checkDeclaredSize(label, what.c_str(), p.width, p.height, std::max<std::uint64_t>(p.channels, 4),
                      sizeof(float), limits);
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
  out.format = TextureFileFormat::Hdr;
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

// ---------------------------------------------------------------------------------------------
// TIFF 6.0: an 8-byte header, then the first IFD: a count, 12-byte entries (tag, type, count,
// value or offset), the next IFD's offset.

class TiffReader {
 public:
  TiffReader(Span b, const std::string& label) : b_(b), label_(label), little_(b[0] == 'I') {}

  std::uint16_t u16(std::uint64_t at) const { return little_ ? le16(b_, at) : be16(b_, at); }
  std::uint32_t u32(std::uint64_t at) const { return little_ ? le32(b_, at) : be32(b_, at); }

  void readDirectory() {
    const std::uint64_t ifd = u32(4);
    if (ifd < 8 || !inside(b_, ifd, 2)) fail(label_, "TIFF first directory lies outside the file");
    const std::uint64_t count = u16(ifd);
    if (!inside(b_, ifd + 2, 12 * count)) fail(label_, "TIFF directory runs past the end of the file");
    for (std::uint64_t i = 0; i < count; ++i) {
      const std::uint64_t entry = ifd + 2 + 12 * i;
      entries_.emplace(u16(entry), entry);  // the first of repeated tags, as libtiff
    }
  }

  bool has(std::uint16_t tag) const { return entries_.count(tag) != 0; }

  // Where a tag's data lies and its size, checked to lie in the file.
  std::pair<std::uint64_t, std::uint64_t> data(std::uint16_t tag) const {
    const std::uint64_t entry = entries_.at(tag);
    const std::uint64_t size = typeSize(u16(entry + 2)) * std::uint64_t{u32(entry + 4)};
    const std::uint64_t offset = size <= 4 ? entry + 8 : u32(entry + 8);
    if (!inside(b_, offset, size)) {
      fail(label_, "TIFF tag " + std::to_string(tag) + " has data outside the file");
    }
    return {offset, size};
  }

  std::uint64_t count(std::uint16_t tag) const { return u32(entries_.at(tag) + 4); }

  // The integer values of a BYTE, SHORT or LONG tag (at most kMaxValues of them).
  std::vector<std::uint64_t> values(std::uint16_t tag) const {
    const std::uint64_t entry = entries_.at(tag);
    const std::uint16_t type = u16(entry + 2);
    if (type != 1 && type != 3 && type != 4) {
      fail(label_, "TIFF tag " + std::to_string(tag) + " has type " + std::to_string(type) +
                       ", not an integer type");
    }
    constexpr std::uint64_t kMaxValues = std::uint64_t{1} << 22;
    if (count(tag) > kMaxValues) fail(label_, "TIFF tag " + std::to_string(tag) + " has too many values");
    const auto [offset, size] = data(tag);
    const std::uint64_t n = count(tag);
    const std::uint64_t step = size / std::max<std::uint64_t>(n, 1);
    std::vector<std::uint64_t> out(n);
    for (std::uint64_t i = 0; i < n; ++i) {
      const std::uint64_t at = offset + i * step;
      out[i] = type == 1 ? b_[at] : type == 3 ? u16(at) : u32(at);
    }
    return out;
  }

  std::uint64_t value(std::uint16_t tag, std::uint64_t fallback) const {
    if (!has(tag)) return fallback;
    const std::vector<std::uint64_t> v = values(tag);
    if (v.empty()) fail(label_, "TIFF tag " + std::to_string(tag) + " has no value");
    return v[0];
  }

  // A per-sample tag's value, which must be the same for every sample.
  std::uint64_t sameForAll(std::uint16_t tag, std::uint64_t samples, std::uint64_t fallback,
                           const char* what) const {
    if (!has(tag)) return fallback;
    const std::vector<std::uint64_t> v = values(tag);
    if (v.empty()) fail(label_, std::string("TIFF ") + what + " has no value");
    for (std::uint64_t i = 1; i < std::min<std::uint64_t>(v.size(), samples); ++i) {
      if (v[i] != v[0]) fail(label_, std::string("TIFF samples differ in ") + what);
    }
    return v[0];
  }

  Span bytes(std::uint16_t tag) const {
    const auto [offset, size] = data(tag);
    return b_.subspan(offset, size);
  }

 private:
  static std::uint64_t typeSize(std::uint16_t type) {
    switch (type) {
      case 1: case 2: case 6: case 7: return 1;
      case 3: case 8: return 2;
      case 4: case 9: case 11: case 13: return 4;
      case 5: case 10: case 12: case 16: case 17: case 18: return 8;
      default: return 1;
    }
  }

  Span b_;
  const std::string& label_;
  bool little_;
  std::map<std::uint16_t, std::uint64_t> entries_;
};

std::string_view tiffCompressionName(std::uint64_t c) {
  switch (c) {
    case 2: case 3: case 4: return "CCITT fax";
    case 6: case 7: return "JPEG";
    case 34712: return "JPEG 2000";
    case 34887: return "LERC";
    case 34925: return "LZMA";
    case 50000: return "Zstandard";
    case 50001: return "WebP";
    case 34676: case 34677: return "SGI LogLuv";
    default: return "unknown";
  }
}

std::string_view tiffPhotometricName(std::uint64_t p) {
  switch (p) {
    case 4: return "transparency mask";
    case 5: return "separated (CMYK)";
    case 6: return "YCbCr";
    case 8: case 9: case 10: return "CIE L*a*b*";
    case 32844: case 32845: return "LogL/LogLuv";
    default: return "unknown";
  }
}

CheckedImageBytes checkTiff(Span b, const std::string& label, const TextureLimits& limits) {
  CheckedImageBytes out;
  out.format = TextureFileFormat::Tiff;
  if (b.size() < 8) fail(label, "TIFF header is truncated");
  TiffReader tiff(b, label);
  if (tiff.u16(2) == 43) fail(label, "BigTIFF is not supported");
  tiff.readDirectory();
  if (!tiff.has(256) || !tiff.has(257)) fail(label, "TIFF has no image width or length");
  if (!tiff.has(262)) fail(label, "TIFF has no photometric interpretation");
  const std::uint64_t width = tiff.value(256, 0);
  const std::uint64_t height = tiff.value(257, 0);
  if (width == 0 || height == 0) {
    fail(label, "TIFF declares a size of " + std::to_string(width) + " x " + std::to_string(height));
  }
  const std::uint64_t samples = tiff.value(277, 1);
  if (samples < 1 || samples > 16) {
    fail(label, "TIFF has " + std::to_string(samples) + " samples per pixel");
  }
  const std::uint64_t bits = tiff.sameForAll(258, samples, 1, "bits per sample");
  const std::uint64_t sampleFormat = tiff.sameForAll(339, samples, 1, "sample format");
  const std::uint64_t photometric = tiff.value(262, 0);
  const std::uint64_t compression = tiff.value(259, 1);
  const std::uint64_t planar = tiff.value(284, 1);
  const std::uint64_t predictor = tiff.value(317, 1);

  if (photometric > 3) {
    fail(label, "TIFF photometric interpretation " + std::to_string(photometric) + " (" +
                    std::string(tiffPhotometricName(photometric)) +
                    ") is not supported (accepted: grey, RGB, palette)");
  }
  if (compression != 1 && compression != 5 && compression != 8 && compression != 32946 &&
      compression != 32773) {
    fail(label, "TIFF compression " + std::to_string(compression) + " (" +
                    std::string(tiffCompressionName(compression)) +
                    ") is not supported (accepted: none, LZW, Deflate, PackBits)");
  }
  if (planar != 1 && planar != 2) fail(label, "TIFF planar configuration " + std::to_string(planar) + " is invalid");
  const bool unsignedInt = sampleFormat == 1 &&
                           (bits == 8 || bits == 16 || ((bits == 1 || bits == 2 || bits == 4) && samples == 1));
  const bool floating = sampleFormat == 3 && (bits == 16 || bits == 32);
  if (!unsignedInt && !floating) {
    fail(label, "TIFF samples of " + std::to_string(bits) + " bits in sample format " +
                    std::to_string(sampleFormat) +
                    " are not supported (accepted: unsigned 8 or 16 bits, 1/2/4-bit grey or "
                    "palette, 16- or 32-bit float)");
  }
  if (predictor < 1 || predictor > 3 || (predictor == 3 && !floating) || (predictor == 2 && floating)) {
    fail(label, "TIFF predictor " + std::to_string(predictor) + " does not suit its samples");
  }
  if (photometric == 2 && samples < 3) fail(label, "TIFF RGB image has fewer than 3 samples");
  if (photometric == 3) {
    if (samples != 1 || bits > 8 || !unsignedInt) {
      fail(label, "TIFF palette image must have one sample of at most 8 bits");
    }
    if (!tiff.has(320) || tiff.count(320) != 3 * (std::uint64_t{1} << bits)) {
      fail(label, "TIFF palette image has no colour map of " +
                      std::to_string(3 * (std::uint64_t{1} << bits)) + " entries");
    }
    tiff.data(320);
  }

  // Strips or tiles: as many as the layout needs, each inside the file (a strip offset past
  // the end corrupts OIIO 2.4.7's heap: crash-rawstrip-offset-past-eof.tif).
  const bool tiled = tiff.has(322);
  const std::uint64_t planes = planar == 2 ? samples : 1;
  const std::uint64_t samplesPerBlock = planar == 2 ? 1 : samples;
  std::uint64_t blockWidth = width;
  std::uint64_t blockHeight = 0;
  std::uint64_t blocks = 0;
  std::uint16_t offsetsTag = 273;
  std::uint16_t countsTag = 279;
  if (tiled) {
    if (!tiff.has(323)) fail(label, "TIFF has a tile width but no tile length");
    blockWidth = tiff.value(322, 0);
    blockHeight = tiff.value(323, 0);
    if (blockWidth == 0 || blockHeight == 0 || blockWidth % 16 != 0 || blockHeight % 16 != 0 ||
        blockWidth > 65536 || blockHeight > 65536) {
      fail(label, "TIFF tile size " + std::to_string(blockWidth) + " x " +
                      std::to_string(blockHeight) + " is invalid (multiples of 16 up to 65536)");
    }
    checkDeclaredSize(label, "TIFF tile", blockWidth, blockHeight, samples, std::max<std::uint64_t>(bits / 8, 1),
                      limits);
    blocks = ((width + blockWidth - 1) / blockWidth) * ((height + blockHeight - 1) / blockHeight) * planes;
    offsetsTag = 324;
    countsTag = 325;
  } else {
    blockHeight = std::min(tiff.value(278, 0xffffffffu), height);
    if (blockHeight == 0) fail(label, "TIFF has zero rows per strip");
    blocks = ((height + blockHeight - 1) / blockHeight) * planes;
  }
  if (!tiff.has(offsetsTag) || !tiff.has(countsTag)) {
    fail(label, std::string("TIFF has no ") + (tiled ? "tile" : "strip") + " offsets or byte counts");
  }
  if (tiff.count(offsetsTag) != blocks || tiff.count(countsTag) != blocks) {
    fail(label, "TIFF lists " + std::to_string(tiff.count(offsetsTag)) + " " +
                    (tiled ? "tiles" : "strips") + " where its layout needs " + std::to_string(blocks));
  }
  const std::vector<std::uint64_t> offsets = tiff.values(offsetsTag);
  const std::vector<std::uint64_t> counts = tiff.values(countsTag);
  const std::uint64_t rowBytes = (blockWidth * bits * samplesPerBlock + 7) / 8;
  const std::uint64_t blocksDown = tiled ? (height + blockHeight - 1) / blockHeight
                                         : (height + blockHeight - 1) / blockHeight;
  const std::uint64_t blocksAcross = tiled ? (width + blockWidth - 1) / blockWidth : 1;
  for (std::uint64_t k = 0; k < blocks; ++k) {
    if (counts[k] == 0 || offsets[k] < 8 || !inside(b, offsets[k], counts[k])) {
      fail(label, std::string("TIFF ") + (tiled ? "tile " : "strip ") + std::to_string(k) +
                      " lies outside the file");
    }
    if (compression == 1) {
      // Uncompressed blocks must hold their rows (the last strip may be shorter).
      const std::uint64_t row = (k % (blocksDown * blocksAcross)) / blocksAcross;
      const std::uint64_t rows = tiled ? blockHeight : std::min(blockHeight, height - row * blockHeight);
      if (counts[k] < rows * rowBytes) {
        fail(label, std::string("TIFF ") + (tiled ? "tile " : "strip ") + std::to_string(k) +
                        " holds " + std::to_string(counts[k]) + " bytes of the " +
                        std::to_string(rows * rowBytes) + " it needs");
      }
    }
  }
  if (tiff.has(34675)) {
    const std::string problem = iccProfileDefect(tiff.bytes(34675));
    if (!problem.empty()) fail(label, "corrupt ICC profile: " + problem);
  }
  if (tiff.has(33723)) {
    const std::string problem = iptcDefect(tiff.bytes(33723));
    if (!problem.empty()) fail(label, "corrupt IPTC block: " + problem);
  }
  if (tiff.has(34665)) {
    const std::uint64_t exif = tiff.value(34665, 0);
    if (exif < 8 || !inside(b, exif, 2)) fail(label, "TIFF EXIF directory lies outside the file");
  }
  out.width = width;
  out.height = height;
  out.channels = photometric == 3 ? 3 : samples;
  return out;
}

// ---------------------------------------------------------------------------------------------
// BMP: a 14-byte file header ("BM", size, reserved, pixel offset), then an info header of 12
// (OS/2 1.x), 40, 52, 56, 108 or 124 bytes, optional bit masks, the palette, the pixels.

CheckedImageBytes checkBmp(Span b, const std::string& label) {
  CheckedImageBytes out;
  out.format = TextureFileFormat::Bmp;
  if (!inside(b, 0, 18)) fail(label, "BMP header is truncated");
  const std::uint64_t pixelOffset = le32(b, 10);
  const std::uint64_t headerSize = le32(b, 14);
  if (headerSize != 12 && headerSize != 40 && headerSize != 52 && headerSize != 56 &&
      headerSize != 108 && headerSize != 124) {
    fail(label, "BMP info header of " + std::to_string(headerSize) + " bytes is not supported");
  }
  if (!inside(b, 14, headerSize)) fail(label, "BMP info header is truncated");
  std::int64_t width = 0;
  std::int64_t height = 0;
  std::uint64_t planes = 0;
  std::uint64_t bpp = 0;
  std::uint64_t compression = 0;
  std::uint64_t coloursUsed = 0;
  std::uint64_t entrySize = 4;
  if (headerSize == 12) {
    width = le16(b, 18);
    height = le16(b, 20);
    planes = le16(b, 22);
    bpp = le16(b, 24);
    entrySize = 3;
  } else {
    width = static_cast<std::int32_t>(le32(b, 18));
    height = static_cast<std::int32_t>(le32(b, 22));
    planes = le16(b, 26);
    bpp = le16(b, 28);
    compression = le32(b, 30);
    coloursUsed = le32(b, 46);
  }
  const bool topDown = height < 0;
  const std::uint64_t rows = static_cast<std::uint64_t>(topDown ? -height : height);
  if (width <= 0 || rows == 0) {
    fail(label, "BMP declares a size of " + std::to_string(width) + " x " + std::to_string(height));
  }
  if (planes != 1) fail(label, "BMP declares " + std::to_string(planes) + " planes");
  if (bpp != 1 && bpp != 4 && bpp != 8 && bpp != 16 && bpp != 24 && bpp != 32) {
    fail(label, "BMP bit depth " + std::to_string(bpp) + " is invalid");
  }
  // Each compression goes with its bit depths (RLE only bottom-up); OIIO 2.4.7 decodes RLE8
  // data in a 32-bit image past its buffer (palette32bit-corrupt.bmp).
  const bool validCompression = compression == 0 ||
                                (compression == 1 && bpp == 8 && !topDown) ||
                                (compression == 2 && bpp == 4 && !topDown) ||
                                (compression == 3 && (bpp == 16 || bpp == 32));
  if (!validCompression) {
    fail(label, "BMP compression " + std::to_string(compression) + " with " + std::to_string(bpp) +
                    " bits per pixel is not supported");
  }
  const std::uint64_t uwidth = static_cast<std::uint64_t>(width);
  const std::uint64_t paletteOffset = 14 + headerSize + (compression == 3 && headerSize == 40 ? 12 : 0);
  std::uint64_t paletteCount = coloursUsed;
  if (bpp <= 8) {
    if (paletteCount == 0) paletteCount = std::uint64_t{1} << bpp;
    if (paletteCount > (std::uint64_t{1} << bpp)) {
      fail(label, "BMP palette of " + std::to_string(paletteCount) + " colours is too large for " +
                      std::to_string(bpp) + " bits per pixel");
    }
  } else if (paletteCount > 256) {
    fail(label, "BMP palette of " + std::to_string(paletteCount) + " colours is too large");
  }
  if (!inside(b, paletteOffset, paletteCount * entrySize)) fail(label, "BMP palette lies outside the file");
  if (pixelOffset < 14 + headerSize || pixelOffset >= b.size()) {
    fail(label, "BMP pixel data offset " + std::to_string(pixelOffset) + " lies outside the file");
  }
  auto badIndex = [&](std::uint64_t index) {
    fail(label, "BMP pixel refers to palette entry " + std::to_string(index) + " of " +
                    std::to_string(paletteCount));
  };
  if (compression == 0 || compression == 3) {
    const std::uint64_t stride = ((uwidth * bpp + 31) / 32) * 4;
    if (uwidth > 0xffffffffu || !inside(b, pixelOffset, stride * rows)) {
      fail(label, "BMP pixel data of " + std::to_string(uwidth) + " x " + std::to_string(rows) +
                      " runs past the end of the file");
    }
    if (bpp <= 8) {
      for (std::uint64_t y = 0; y < rows; ++y) {
        const std::uint64_t row = pixelOffset + y * stride;
        for (std::uint64_t x = 0; x < uwidth; ++x) {
          const std::uint64_t bit = x * bpp;
          const std::uint64_t index = (b[row + bit / 8] >> (8 - bpp - bit % 8)) & ((1u << bpp) - 1);
          if (index >= paletteCount) badIndex(index);
        }
      }
    }
  } else {
    // RLE8 / RLE4: (count, value) runs, or escapes 0 0 (end of line), 0 1 (end of bitmap),
    // 0 2 dx dy (delta), 0 n (n literal pixels, padded to an even byte count).
    std::uint64_t at = pixelOffset;
    std::uint64_t x = 0;
    std::uint64_t y = 0;
    auto place = [&](std::uint64_t count) {
      if (y >= rows || x + count > uwidth) {
        fail(label, "BMP run-length data writes outside the image (row " + std::to_string(y) + ")");
      }
      x += count;
    };
    while (inside(b, at, 2)) {
      const std::uint8_t count = b[at];
      const std::uint8_t value = b[at + 1];
      at += 2;
      if (count > 0) {
        place(count);
        if (bpp == 8) {
          if (value >= paletteCount) badIndex(value);
        } else if ((value >> 4) >= paletteCount || (count > 1 && (value & 15) >= paletteCount)) {
          badIndex(std::max(value >> 4, value & 15));
        }
      } else if (value == 0) {
        x = 0;
        ++y;
      } else if (value == 1) {
        break;
      } else if (value == 2) {
        if (!inside(b, at, 2)) break;
        x += b[at];
        y += b[at + 1];
        at += 2;
      } else {
        place(value);
        const std::uint64_t bytes = bpp == 8 ? value : (value + 1u) / 2;
        if (!inside(b, at, bytes)) fail(label, "BMP run-length data is truncated");
        for (std::uint64_t k = 0; k < value; ++k) {
          const std::uint64_t index = bpp == 8 ? b[at + k] : (k % 2 == 0 ? b[at + k / 2] >> 4 : b[at + k / 2] & 15);
          if (index >= paletteCount) badIndex(index);
        }
        at += bytes + (bytes % 2);
      }
    }
  }
  out.width = uwidth;
  out.height = rows;
  out.channels = bpp == 32 ? 4 : 3;
  return out;
}

// ---------------------------------------------------------------------------------------------
// TGA (Truevision TGA 2.0): an 18-byte header, the image ID, the colour map, the pixels
// (RLE packets for types 9-11), and in 2.0 files a 26-byte footer "TRUEVISION-XFILE.\0".
// TGA has no leading signature, so it is tried after every format that has one.

constexpr std::string_view kTgaSignature("TRUEVISION-XFILE.\0", 18);

bool hasTgaFooter(Span b) {
  return b.size() >= 18 + 26 && startsWith(b, kTgaSignature, b.size() - 18);
}

bool looksLikeTga(Span b) {
  if (b.size() < 18) return false;
  const std::uint8_t cmapType = b[1];
  const std::uint8_t type = b[2];
  const std::uint8_t cmapSize = b[7];
  const std::uint8_t bpp = b[16];
  const bool validType = type == 1 || type == 2 || type == 3 || type == 9 || type == 10 || type == 11;
  const bool validDepth = bpp == 8 || bpp == 15 || bpp == 16 || bpp == 24 || bpp == 32;
  const bool validMap = cmapType == 0 || (cmapType == 1 && (cmapSize == 15 || cmapSize == 16 ||
                                                            cmapSize == 24 || cmapSize == 32));
  return hasTgaFooter(b) ||
         (validType && validDepth && validMap && le16(b, 12) > 0 && le16(b, 14) > 0 && (b[17] & 0xc0) == 0);
}

CheckedImageBytes checkTga(Span b, const std::string& label) {
  CheckedImageBytes out;
  out.format = TextureFileFormat::Targa;
  if (b.size() < 18) fail(label, "TGA header is truncated");
  const std::uint64_t idLength = b[0];
  const std::uint8_t cmapType = b[1];
  const std::uint8_t type = b[2];
  const std::uint64_t cmapFirst = le16(b, 3);
  const std::uint64_t cmapLength = le16(b, 5);
  const std::uint8_t cmapSize = b[7];
  const std::uint64_t width = le16(b, 12);
  const std::uint64_t height = le16(b, 14);
  const std::uint8_t bpp = b[16];
  const std::uint8_t attributes = b[17];
  const bool mapped = type == 1 || type == 9;
  const bool rgb = type == 2 || type == 10;
  const bool grey = type == 3 || type == 11;
  const bool rle = type >= 9;
  if (!mapped && !rgb && !grey) fail(label, "TGA image type " + std::to_string(type) + " is not supported");
  if (cmapType > 1) fail(label, "TGA colour map type " + std::to_string(cmapType) + " is invalid");
  if (width == 0 || height == 0) {
    fail(label, "TGA declares a size of " + std::to_string(width) + " x " + std::to_string(height));
  }
  if ((attributes & 0xc0) != 0) fail(label, "TGA interleaved rows are not supported");
  if (cmapType == 1 && cmapSize != 15 && cmapSize != 16 && cmapSize != 24 && cmapSize != 32) {
    fail(label, "TGA colour map entries of " + std::to_string(cmapSize) + " bits are invalid");
  }
  // Colour-mapped pixels are 8-bit indices into a map that starts at entry 0 (OIIO 2.4.7
  // indexes its palette with wider pixels unchecked: crash-20250423.tga).
  if (mapped && (cmapType != 1 || bpp != 8 || cmapFirst != 0 || cmapLength == 0)) {
    fail(label, "TGA colour-mapped image needs 8-bit indices into a colour map starting at entry 0"
                " (has " + std::to_string(bpp) + "-bit pixels, map of " + std::to_string(cmapLength) +
                    " entries from " + std::to_string(cmapFirst) + ")");
  }
  if (rgb && bpp != 15 && bpp != 16 && bpp != 24 && bpp != 32) {
    fail(label, "TGA true-colour pixels of " + std::to_string(bpp) + " bits are invalid");
  }
  if (grey && ((bpp != 8 && bpp != 16) || cmapType != 0)) {
    fail(label, "TGA grey image needs 8- or 16-bit pixels and no colour map");
  }
  const std::uint64_t mapBytes = cmapType == 1 ? cmapLength * ((cmapSize + 7u) / 8u) : 0;
  const std::uint64_t dataStart = 18 + idLength + mapBytes;
  const std::uint64_t pixelBytes = (bpp + 7u) / 8u;
  const std::uint64_t pixels = width * height;
  // The footer (and the extension area it points to) is removed below, so it is no bound.
  const std::uint64_t end = hasTgaFooter(b) ? b.size() - 26 : b.size();
  const Span body = b.first(end);
  if (!inside(body, 0, dataStart)) fail(label, "TGA colour map runs past the end of the file");
  auto checkIndex = [&](std::uint64_t at) {
    if (mapped && body[at] >= cmapLength) {
      fail(label, "TGA pixel refers to colour map entry " + std::to_string(body[at]) + " of " +
                      std::to_string(cmapLength));
    }
  };
  if (!rle) {
    if (!inside(body, dataStart, pixels * pixelBytes)) {
      fail(label, "TGA pixel data of " + std::to_string(width) + " x " + std::to_string(height) +
                      " runs past the end of the file");
    }
    for (std::uint64_t k = 0; mapped && k < pixels; ++k) checkIndex(dataStart + k);
  } else {
    // Packets: a header byte (high bit: run), count = low 7 bits + 1, then one pixel (run)
    // or count pixels (raw). A packet may not run past the last pixel.
    std::uint64_t at = dataStart;
    std::uint64_t done = 0;
    while (done < pixels) {
      if (!inside(body, at, 1)) fail(label, "TGA run-length data is truncated");
      const std::uint8_t header = body[at++];
      const std::uint64_t count = (header & 0x7fu) + 1u;
      if (count > pixels - done) fail(label, "TGA run-length packet runs past the last pixel");
      const std::uint64_t stored = (header & 0x80) ? 1 : count;
      if (!inside(body, at, stored * pixelBytes)) fail(label, "TGA run-length data is truncated");
      for (std::uint64_t k = 0; mapped && k < stored; ++k) checkIndex(at + k);
      at += stored * pixelBytes;
      done += count;
    }
  }
  if (hasTgaFooter(b)) out.rewritten.assign(b.begin(), b.begin() + static_cast<std::ptrdiff_t>(end));
  out.width = width;
  out.height = height;
  out.channels = grey ? (bpp == 16 ? 2 : 1) : (bpp == 32 ? 4 : 3);
  return out;
}

}  // namespace

// Each factor is bounded before the products, so none overflows 64 bits.
void checkDeclaredSize(const std::string& label, const char* what, std::uint64_t width,
                       std::uint64_t height, std::uint64_t channels, std::uint64_t bytesPerValue,
                       const TextureLimits& limits) {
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

std::string_view textureFormatName(TextureFileFormat format) {
  switch (format) {
    case TextureFileFormat::Png: return "PNG";
    case TextureFileFormat::Jpeg: return "JPEG";
    case TextureFileFormat::OpenExr: return "OpenEXR";
    case TextureFileFormat::Hdr: return "Radiance HDR";
    case TextureFileFormat::Tiff: return "TIFF";
    case TextureFileFormat::Bmp: return "BMP";
    case TextureFileFormat::Targa: return "TGA";
  }
  return {};
}

std::string_view oiioPluginName(TextureFileFormat format) {
  switch (format) {
    case TextureFileFormat::Png: return "png";
    case TextureFileFormat::Jpeg: return "jpeg";
    case TextureFileFormat::OpenExr: return "openexr";
    case TextureFileFormat::Hdr: return "hdr";
    case TextureFileFormat::Tiff: return "tiff";
    case TextureFileFormat::Bmp: return "bmp";
    case TextureFileFormat::Targa: return "targa";
  }
  return {};
}

namespace {

CheckedImageBytes identify(Span b, const std::string& label, const TextureLimits& limits) {
  if (b.empty()) fail(label, "is empty");
  if (startsWith(b, "\x89PNG\r\n\x1a\n")) return checkPng(b, label);
  if (startsWith(b, "\xff\xd8\xff")) return checkJpeg(b, label);
  if (startsWith(b, "\x76\x2f\x31\x01")) return checkExr(b, label, limits);
  if (startsWith(b, "#?RADIANCE") || startsWith(b, "#?RGBE")) return checkHdr(b, label);
  if (startsWith(b, std::string_view("II*\0", 4)) || startsWith(b, std::string_view("MM\0*", 4)) ||
      startsWith(b, std::string_view("II+\0", 4)) || startsWith(b, std::string_view("MM\0+", 4))) {
    return checkTiff(b, label, limits);
  }
  if (startsWith(b, "BM")) return checkBmp(b, label);
  if (const std::string_view name = refusedFormat(b); !name.empty()) {
    fail(label, std::string(name) + " is not a supported texture format (accepted: " +
                    std::string(kAccepted) + ")");
  }
  if (looksLikeTga(b)) return checkTga(b, label);
  if (looksLikeText(b)) {
    fail(label, "is a text file, not an image (accepted: " + std::string(kAccepted) + ")");
  }
  fail(label, "is not an image in a supported format (first bytes " + hexBytes(b, 8) +
                  "; accepted: " + std::string(kAccepted) + ")");
}

}  // namespace

CheckedImageBytes checkImageBytes(std::span<const std::uint8_t> b, const std::string& label,
                                  const TextureLimits& limits) {
  CheckedImageBytes out = identify(b, label, limits);
  if (out.width != 0) {
    const std::string what = std::string(textureFormatName(out.format)) + " header";
    checkDeclaredSize(label, what.c_str(), out.width, out.height, std::max<std::uint64_t>(out.channels, 4),
                      sizeof(float), limits);
  }
  return out;
}

}  // namespace crossray
