#include <map>
#include <vector>

#include "input/image_format_detail.hpp"

namespace crossray {

namespace format_detail {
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
    if (!inside(b_, ifd + 2, 12 * count)) {
      fail(label_, "TIFF directory runs past the end of the file");
    }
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
    if (count(tag) > kMaxValues) {
      fail(label_, "TIFF tag " + std::to_string(tag) + " has too many values");
    }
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
      case 1:
      case 2:
      case 6:
      case 7: return 1;
      case 3:
      case 8: return 2;
      case 4:
      case 9:
      case 11:
      case 13: return 4;
      case 5:
      case 10:
      case 12:
      case 16:
      case 17:
      case 18: return 8;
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
    case 2:
    case 3:
    case 4: return "CCITT fax";
    case 6:
    case 7: return "JPEG";
    case 34712: return "JPEG 2000";
    case 34887: return "LERC";
    case 34925: return "LZMA";
    case 50000: return "Zstandard";
    case 50001: return "WebP";
    case 34676:
    case 34677: return "SGI LogLuv";
    default: return "unknown";
  }
}

std::string_view tiffPhotometricName(std::uint64_t p) {
  switch (p) {
    case 4: return "transparency mask";
    case 5: return "separated (CMYK)";
    case 6: return "YCbCr";
    case 8:
    case 9:
    case 10: return "CIE L*a*b*";
    case 32844:
    case 32845: return "LogL/LogLuv";
    default: return "unknown";
  }
}

}  // namespace

CheckedImageBytes checkTiff(Span b, const std::string& label, const ImageLimits& limits) {
  CheckedImageBytes out;
  out.format = ImageFileFormat::Tiff;
  if (b.size() < 8) fail(label, "TIFF header is truncated");
  TiffReader tiff(b, label);
  if (tiff.u16(2) == 43) fail(label, "BigTIFF is not supported");
  tiff.readDirectory();
  if (!tiff.has(256) || !tiff.has(257)) fail(label, "TIFF has no image width or length");
  if (!tiff.has(262)) fail(label, "TIFF has no photometric interpretation");
  const std::uint64_t width = tiff.value(256, 0);
  const std::uint64_t height = tiff.value(257, 0);
  if (width == 0 || height == 0) {
    fail(label,
         "TIFF declares a size of " + std::to_string(width) + " x " + std::to_string(height));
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
  if (planar != 1 && planar != 2) {
    fail(label, "TIFF planar configuration " + std::to_string(planar) + " is invalid");
  }
  const bool subByte = (bits == 1 || bits == 2 || bits == 4) && samples == 1;
  const bool unsignedInt = sampleFormat == 1 && (bits == 8 || bits == 16 || subByte);
  const bool floating = sampleFormat == 3 && (bits == 16 || bits == 32);
  if (!unsignedInt && !floating) {
    fail(label, "TIFF samples of " + std::to_string(bits) + " bits in sample format " +
                    std::to_string(sampleFormat) +
                    " are not supported (accepted: unsigned 8 or 16 bits, 1/2/4-bit grey or "
                    "palette, 16- or 32-bit float)");
  }
  if (predictor < 1 || predictor > 3 || (predictor == 3 && !floating) ||
      (predictor == 2 && floating)) {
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
    checkDeclaredSize(label, "TIFF tile", blockWidth, blockHeight, samples,
                      std::max<std::uint64_t>(bits / 8, 1), limits);
    blocks = ((width + blockWidth - 1) / blockWidth) * ((height + blockHeight - 1) / blockHeight) *
             planes;
    offsetsTag = 324;
    countsTag = 325;
  } else {
    blockHeight = std::min(tiff.value(278, 0xffffffffu), height);
    if (blockHeight == 0) fail(label, "TIFF has zero rows per strip");
    blocks = ((height + blockHeight - 1) / blockHeight) * planes;
  }
  if (!tiff.has(offsetsTag) || !tiff.has(countsTag)) {
    fail(label,
         std::string("TIFF has no ") + (tiled ? "tile" : "strip") + " offsets or byte counts");
  }
  if (tiff.count(offsetsTag) != blocks || tiff.count(countsTag) != blocks) {
    fail(label, "TIFF lists " + std::to_string(tiff.count(offsetsTag)) + " " +
                    (tiled ? "tiles" : "strips") + " where its layout needs " +
                    std::to_string(blocks));
  }
  const std::vector<std::uint64_t> offsets = tiff.values(offsetsTag);
  const std::vector<std::uint64_t> counts = tiff.values(countsTag);
  const std::uint64_t rowBytes = (blockWidth * bits * samplesPerBlock + 7) / 8;
  const std::uint64_t blocksDown =
      tiled ? (height + blockHeight - 1) / blockHeight : (height + blockHeight - 1) / blockHeight;
  const std::uint64_t blocksAcross = tiled ? (width + blockWidth - 1) / blockWidth : 1;
  for (std::uint64_t k = 0; k < blocks; ++k) {
    if (counts[k] == 0 || offsets[k] < 8 || !inside(b, offsets[k], counts[k])) {
      fail(label, std::string("TIFF ") + (tiled ? "tile " : "strip ") + std::to_string(k) +
                      " lies outside the file");
    }
    if (compression == 1) {
      // Uncompressed blocks must hold their rows (the last strip may be shorter).
      const std::uint64_t row = (k % (blocksDown * blocksAcross)) / blocksAcross;
      const std::uint64_t rows =
          tiled ? blockHeight : std::min(blockHeight, height - row * blockHeight);
      if (counts[k] < rows * rowBytes) {
        fail(label, std::string("TIFF ") + (tiled ? "tile " : "strip ") + std::to_string(k) +
                        " holds " + std::to_string(counts[k]) + " bytes of the " +
                        std::to_string(rows * rowBytes) + " it needs");
      }
    }
  }
  if (tiff.has(34675)) {
    const std::string problem = iccProfileProblem(tiff.bytes(34675));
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

}  // namespace format_detail
}  // namespace crossray
