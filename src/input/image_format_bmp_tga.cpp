#include "input/image_format_detail.hpp"

namespace crossray::format_detail {

// ---------------------------------------------------------------------------------------------
// BMP: a 14-byte file header ("BM", size, reserved, pixel offset), then an info header of 12
// (OS/2 1.x), 40, 52, 56, 108 or 124 bytes, optional bit masks, the palette, the pixels.

CheckedImageBytes checkBmp(Span b, const std::string& label) {
  CheckedImageBytes out;
  out.format = ImageFileFormat::Bmp;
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
  const bool validCompression = compression == 0 || (compression == 1 && bpp == 8 && !topDown) ||
                                (compression == 2 && bpp == 4 && !topDown) ||
                                (compression == 3 && (bpp == 16 || bpp == 32));
  if (!validCompression) {
    fail(label, "BMP compression " + std::to_string(compression) + " with " + std::to_string(bpp) +
                    " bits per pixel is not supported");
  }
  const std::uint64_t uwidth = static_cast<std::uint64_t>(width);
  const std::uint64_t masks = compression == 3 && headerSize == 40 ? 12 : 0;
  const std::uint64_t paletteOffset = 14 + headerSize + masks;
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
  if (!inside(b, paletteOffset, paletteCount * entrySize)) {
    fail(label, "BMP palette lies outside the file");
  }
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
          const std::uint64_t nibbles = b[at + k / 2];
          const std::uint64_t index = bpp == 8     ? b[at + k]
                                      : k % 2 == 0 ? nibbles >> 4
                                                   : nibbles & 15;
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

namespace {

constexpr std::string_view kTgaSignature("TRUEVISION-XFILE.\0", 18);

bool hasTgaFooter(Span b) {
  return b.size() >= 18 + 26 && startsWith(b, kTgaSignature, b.size() - 18);
}

}  // namespace

bool looksLikeTga(Span b) {
  if (b.size() < 18) return false;
  const std::uint8_t cmapType = b[1];
  const std::uint8_t type = b[2];
  const std::uint8_t cmapSize = b[7];
  const std::uint8_t bpp = b[16];
  const bool validType =
      type == 1 || type == 2 || type == 3 || type == 9 || type == 10 || type == 11;
  const bool validDepth = bpp == 8 || bpp == 15 || bpp == 16 || bpp == 24 || bpp == 32;
  const bool validMap =
      cmapType == 0 ||
      (cmapType == 1 && (cmapSize == 15 || cmapSize == 16 || cmapSize == 24 || cmapSize == 32));
  return hasTgaFooter(b) || (validType && validDepth && validMap && le16(b, 12) > 0 &&
                             le16(b, 14) > 0 && (b[17] & 0xc0) == 0);
}

CheckedImageBytes checkTga(Span b, const std::string& label) {
  CheckedImageBytes out;
  out.format = ImageFileFormat::Targa;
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
  if (!mapped && !rgb && !grey) {
    fail(label, "TGA image type " + std::to_string(type) + " is not supported");
  }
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
    fail(label,
         "TGA colour-mapped image needs 8-bit indices into a colour map starting at entry 0"
         " (has " +
             std::to_string(bpp) + "-bit pixels, map of " + std::to_string(cmapLength) +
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
  if (hasTgaFooter(b)) {
    out.rewritten.assign(b.begin(), b.begin() + static_cast<std::ptrdiff_t>(end));
  }
  out.width = width;
  out.height = height;
  out.channels = grey ? (bpp == 16 ? 2 : 1) : (bpp == 32 ? 4 : 3);
  return out;
}

}  // namespace crossray::format_detail
