#include "input/exr_decode.hpp"

#include <ImfChannelList.h>
#include <ImfChromaticitiesAttribute.h>
#include <ImfCompressionAttribute.h>
#include <ImfDoubleAttribute.h>
#include <ImfFloatAttribute.h>
#include <ImfFrameBuffer.h>
#include <ImfHeader.h>
#include <ImfIO.h>
#include <ImfInputPart.h>
#include <ImfIntAttribute.h>
#include <ImfMatrixAttribute.h>
#include <ImfMultiPartInputFile.h>
#include <ImfPartType.h>
#include <ImfStringAttribute.h>
#include <ImfTileDescriptionAttribute.h>
#include <ImfVecAttribute.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <cstdio>
#include <cstring>
#include <map>
#include <new>
#include <stdexcept>

#include "math/errors.hpp"

namespace crossray {
namespace {

// OpenEXR's input stream over the bytes in memory.
class MemoryInput : public Imf::IStream {
 public:
  explicit MemoryInput(std::span<const std::uint8_t> bytes)
      : Imf::IStream("memory"), bytes_(bytes) {}
  bool read(char c[], int n) override {
    if (n < 0 || static_cast<std::uint64_t>(n) > bytes_.size() - position_) {
      throw std::runtime_error("unexpected end of file");
    }
    std::memcpy(c, bytes_.data() + position_, static_cast<std::size_t>(n));
    position_ += static_cast<std::uint64_t>(n);
    return position_ < bytes_.size();
  }
  std::uint64_t tellg() override { return position_; }
  void seekg(std::uint64_t position) override {
    position_ = std::min<std::uint64_t>(position, bytes_.size());
  }

 private:
  std::span<const std::uint8_t> bytes_;
  std::uint64_t position_ = 0;
};

bool sameIgnoringCase(const std::string& a, const char* b) {
  return a.size() == std::strlen(b) && std::equal(a.begin(), a.end(), b, [](char x, char y) {
           return std::tolower(static_cast<unsigned char>(x)) ==
                  std::tolower(static_cast<unsigned char>(y));
         });
}

// The position of a channel's suffix in OIIO's priority list (10000 when not in it). A layer
// with X and Y or Z holds a position or normal: its X Y Z follow the colours, and Z loses its
// depth place.
int specialIndex(const std::string& suffix, bool xyz) {
  static const char* const usual[] = {"R",    "Red",  "G",  "Green", "B",     "Blue", "Y",
                                      "real", "imag", "A",  "Alpha", "AR",    "RA",   "AG",
                                      "GA",   "AB",   "BA", "Z",     "Depth", "Zback"};
  static const char* const positions[] = {"R",  "Red", "G",    "Green", "B",  "Blue",  "X",
                                          "Y",  "Z",   "real", "imag",  "A",  "Alpha", "AR",
                                          "RA", "AG",  "GA",   "AB",    "BA", "Depth", "Zback"};
  const auto find = [&](const auto& names) {
    for (std::size_t i = 0; i < std::size(names); ++i) {
      if (sameIgnoringCase(suffix, names[i])) return static_cast<int>(i);
    }
    return 10000;
  };
  return xyz ? find(positions) : find(usual);
}

struct ChannelOrder {
  std::string name, layer, suffix;
  int special = 0;
  Imf::PixelType type = Imf::FLOAT;
};

// OIIO's order of a file's channels (OpenEXR's is by name): layer by layer (the name up to
// its last '.', unlayered channels first), within a layer by specialIndex, then by name.
std::vector<ChannelOrder> orderedChannels(const Imf::ChannelList& list) {
  std::vector<ChannelOrder> channels;
  for (auto c = list.begin(); c != list.end(); ++c) {
    ChannelOrder o;
    o.name = c.name();
    const std::size_t dot = o.name.find_last_of('.');
    o.layer = dot == std::string::npos ? std::string() : o.name.substr(0, dot + 1);
    o.suffix = dot == std::string::npos ? o.name : o.name.substr(dot + 1);
    o.type = c.channel().type;
    channels.push_back(std::move(o));
  }
  std::stable_sort(channels.begin(), channels.end(),
                   [](const ChannelOrder& a, const ChannelOrder& b) { return a.layer < b.layer; });
  for (auto begin = channels.begin(); begin != channels.end();) {
    auto end = begin;
    while (end != channels.end() && end->layer == begin->layer) ++end;
    const auto has = [&](const char* suffix) {
      return std::any_of(begin, end,
                         [&](const ChannelOrder& c) { return sameIgnoringCase(c.suffix, suffix); });
    };
    const bool xyz = has("X") && (has("Y") || has("Z"));
    for (auto c = begin; c != end; ++c) c->special = specialIndex(c->suffix, xyz);
    std::stable_sort(begin, end, [](const ChannelOrder& a, const ChannelOrder& b) {
      if (a.special != b.special) return a.special < b.special;
      return a.suffix < b.suffix;
    });
    begin = end;
  }
  return channels;
}

std::string floatsText(const float* v, int n) {
  std::string text;
  for (int i = 0; i < n; ++i) {
    char number[32];
    std::snprintf(number, sizeof number, "%g", static_cast<double>(v[i]));
    text += (i == 0 ? "" : ", ") + std::string(number);
  }
  return text;
}

const char* compressionName(Imf::Compression c) {
  switch (c) {
    case Imf::NO_COMPRESSION: return "none";
    case Imf::RLE_COMPRESSION: return "rle";
    case Imf::ZIPS_COMPRESSION: return "zips";
    case Imf::ZIP_COMPRESSION: return "zip";
    case Imf::PIZ_COMPRESSION: return "piz";
    case Imf::PXR24_COMPRESSION: return "pxr24";
    case Imf::B44_COMPRESSION: return "b44";
    case Imf::B44A_COMPRESSION: return "b44a";
    case Imf::DWAA_COMPRESSION: return "dwaa";
    case Imf::DWAB_COMPRESSION: return "dwab";
    default: return "unknown";
  }
}

// The header's attributes under the names and in the forms OIIO 2.4 reports them.
void addAttributes(const Imf::Header& header, int parts, ImageHeader& out) {
  static const std::map<std::string, std::string> renamed = {
      {"cameraTransform", "worldtocamera"},
      {"capDate", "DateTime"},
      {"comments", "ImageDescription"},
      {"owner", "Copyright"},
      {"pixelAspectRatio", "PixelAspectRatio"},
      {"xDensity", "XResolution"},
      {"expTime", "ExposureTime"},
      {"aperture", "FNumber"},
      {"chunkCount", "openexr:chunkCount"},
      {"dwaCompressionLevel", "openexr:dwaCompressionLevel"},
      {"channels", ""},
      {"dataWindow", ""},
      {"displayWindow", ""},
      {"envmap", ""},
      {"tiles", ""},
      {"lineOrder", ""},
      {"type", ""},
      {"name", ""},
      {"version", ""}};
  auto& attributes = out.attributes;
  for (auto it = header.begin(); it != header.end(); ++it) {
    std::string name = it.name();
    const auto r = renamed.find(name);
    if (r != renamed.end()) name = r->second;
    if (name.empty()) continue;
    const Imf::Attribute& a = it.attribute();
    if (const auto* s = dynamic_cast<const Imf::StringAttribute*>(&a)) {
      attributes.emplace_back(name, s->value());
    } else if (const auto* i = dynamic_cast<const Imf::IntAttribute*>(&a)) {
      attributes.emplace_back(name, i->value());
    } else if (const auto* f = dynamic_cast<const Imf::FloatAttribute*>(&a)) {
      attributes.emplace_back(name, f->value());
    } else if (const auto* d = dynamic_cast<const Imf::DoubleAttribute*>(&a)) {
      const float value = static_cast<float>(d->value());
      attributes.emplace_back(name, floatsText(&value, 1));
    } else if (const auto* c = dynamic_cast<const Imf::CompressionAttribute*>(&a)) {
      attributes.emplace_back(name, std::string(compressionName(c->value())));
    } else if (const auto* ch = dynamic_cast<const Imf::ChromaticitiesAttribute*>(&a)) {
      const Imf::Chromaticities& v = ch->value();
      const float values[8] = {v.red.x,  v.red.y,  v.green.x, v.green.y,
                               v.blue.x, v.blue.y, v.white.x, v.white.y};
      attributes.emplace_back(name, floatsText(values, 8));
    } else if (const auto* v2 = dynamic_cast<const Imf::V2fAttribute*>(&a)) {
      const float values[2] = {v2->value().x, v2->value().y};
      attributes.emplace_back(name, floatsText(values, 2));
    } else if (const auto* m = dynamic_cast<const Imf::M44fAttribute*>(&a)) {
      // Row by row (worldToCamera, worldToNDC): the 16 numbers iinfo prints.
      attributes.emplace_back(name, floatsText(m->value()[0], 16));
      std::array<float, 16> exact;
      std::copy(m->value()[0], m->value()[0] + 16, exact.begin());
      out.matrices.emplace_back(it.name(), exact);  // the file's own name, to write it back
    }
    // Other types (double matrices, timecodes, previews...) are not reported.
  }
  attributes.emplace_back("oiio:ColorSpace", std::string("Linear"));
  attributes.emplace_back("oiio:subimages", parts);
}

class ExrImageReader : public ImageReader {
 public:
  ExrImageReader(std::span<const std::uint8_t> bytes, std::string label)
      : stream_(bytes), label_(std::move(label)) {}

  // Opens part 0 and fills `header` (see openExrImage).
  void open(const CheckedImageBytes& checked, const ImageLimits& limits, ImageHeader& header) {
    multi_ = std::make_unique<Imf::MultiPartInputFile>(stream_);
    const int parts = multi_->parts();
    const Imf::Header& h = multi_->header(0);
    if (h.hasType() && Imf::isDeepData(h.type())) {
      throw InputError(label_ + ": deep images are not supported");
    }
    part_ = std::make_unique<Imf::InputPart>(*multi_, 0);
    // A file whose chunk table lacks tiles or scan lines cannot be read whole: refused here,
    // before the caller allocates the pixels its header declares.
    if (!part_->isComplete()) {
      throw InputError(label_ + ": OpenEXR file is incomplete: some of its " +
                       (h.hasTileDescription() ? "tiles" : "scan lines") + " are missing");
    }
    const Imath::Box2i& data = h.dataWindow();
    const Imath::Box2i& display = h.displayWindow();
    const std::int64_t width = std::int64_t{data.max.x} - data.min.x + 1;
    const std::int64_t height = std::int64_t{data.max.y} - data.min.y + 1;
    const auto dim = [](std::int64_t v) {
      return static_cast<std::uint64_t>(std::max<std::int64_t>(v, 0));
    };
    channels_ = orderedChannels(h.channels());
    for (const ChannelOrder& c : channels_) {
      const Imf::Channel& channel = h.channels()[c.name];
      if (channel.xSampling != 1 || channel.ySampling != 1) {
        throw InputError(label_ + ": OpenEXR channel '" + c.name +
                         "' is subsampled, which is not supported");
      }
    }
    const std::uint64_t count = channels_.size();
    std::uint64_t valueBytes = 1;
    for (const ChannelOrder& c : channels_)
      valueBytes = std::max<std::uint64_t>(valueBytes, c.type == Imf::HALF ? 2 : 4);
    checkDeclaredSize(label_, "image", dim(width), dim(height), std::max<std::uint64_t>(count, 4),
                      sizeof(float), limits);
    checkDeclaredSize(label_, "image", dim(width), dim(height), count, valueBytes, limits);
    if (h.hasTileDescription()) {
      const Imf::TileDescription& t = h.tileDescription();
      checkDeclaredSize(label_, "tile", t.xSize, t.ySize, count,
                        std::max<std::uint64_t>(valueBytes, sizeof(float)), limits);
    }
    if (checked.width != 0 && (checked.width != dim(width) || checked.height != dim(height))) {
      throw InputError(label_ + ": OpenEXR header declares " + std::to_string(checked.width) +
                       " x " + std::to_string(checked.height) + " but decodes as " +
                       std::to_string(width) + " x " + std::to_string(height));
    }
    header.width = static_cast<int>(width);
    header.height = static_cast<int>(height);
    header.channels = static_cast<int>(count);
    header.x = data.min.x;
    header.y = data.min.y;
    header.fullX = display.min.x;
    header.fullY = display.min.y;
    header.fullWidth = static_cast<int>(std::int64_t{display.max.x} - display.min.x + 1);
    header.fullHeight = static_cast<int>(std::int64_t{display.max.y} - display.min.y + 1);
    for (const ChannelOrder& c : channels_) {
      header.channelNames.push_back(c.name);
      header.channelTypes.emplace_back(c.type == Imf::HALF   ? "half"
                                       : c.type == Imf::UINT ? "uint"
                                                             : "float");
    }
    addAttributes(h, parts, header);
    width_ = header.width;
    height_ = header.height;
  }

  StoredSamples storedSamples(int channels) const override {
    bool integer = false, floating = false;
    for (int c = 0; c < channels && c < static_cast<int>(channels_.size()); ++c) {
      (channels_[static_cast<std::size_t>(c)].type == Imf::UINT ? integer : floating) = true;
    }
    return integer && !floating ? StoredSamples::OtherInteger : StoredSamples::Float;
  }

  void read(int channels, SampleType type, void* out) override {
    try {
      readPixels(channels, type, out);
    } catch (const InputError&) { throw; } catch (const std::bad_alloc&) {
      throw;
    } catch (const std::exception& e) {
      throw InputError(label_ + ": OpenEXR pixels unreadable: " + e.what());
    }
  }

 private:
  void readPixels(int channels, SampleType type, void* out) {
    const Imath::Box2i& data = part_->header().dataWindow();
    const std::size_t count = static_cast<std::size_t>(std::max(channels, 0));
    const std::size_t pixels = static_cast<std::size_t>(width_) * static_cast<std::size_t>(height_);
    // Every channel as float (unsigned integers as stored, normalized below), interleaved.
    std::vector<float> floats;
    std::vector<std::uint32_t> integers;
    float* values = type == SampleType::Float ? static_cast<float*>(out) : nullptr;
    if (values == nullptr) {
      floats.resize(pixels * count);
      values = floats.data();
    }
    for (std::size_t c = 0; c < count && c < channels_.size(); ++c) {
      if (channels_[c].type == Imf::UINT) integers.resize(pixels * count);
    }
    const std::ptrdiff_t corner =
        static_cast<std::ptrdiff_t>(data.min.x) + static_cast<std::ptrdiff_t>(data.min.y) * width_;
    Imf::FrameBuffer frameBuffer;
    for (std::size_t c = 0; c < count && c < channels_.size(); ++c) {
      const bool integer = channels_[c].type == Imf::UINT;
      const std::size_t size = integer ? sizeof(std::uint32_t) : sizeof(float);
      char* first = integer ? reinterpret_cast<char*>(integers.data() + c)
                            : reinterpret_cast<char*>(values + c);
      char* base = first - corner * static_cast<std::ptrdiff_t>(size * count);
      frameBuffer.insert(channels_[c].name,
                         Imf::Slice(integer ? Imf::UINT : Imf::FLOAT, base, size * count,
                                    size * count * static_cast<std::size_t>(width_)));
    }
    part_->setFrameBuffer(frameBuffer);
    part_->readPixels(data.min.y, data.max.y);
    for (std::size_t c = 0; c < count && c < channels_.size(); ++c) {
      if (channels_[c].type != Imf::UINT) continue;
      for (std::size_t p = 0; p < pixels; ++p) {
        values[p * count + c] = static_cast<float>(integers[p * count + c] / 4294967295.0);
      }
    }
    if (type == SampleType::Float) return;
    // 8- or 16-bit: clamped to [0, 1] and rounded.
    const double scale = type == SampleType::UInt8 ? 255.0 : 65535.0;
    for (std::size_t i = 0; i < pixels * count; ++i) {
      const double v = std::clamp(static_cast<double>(floats[i]), 0.0, 1.0) * scale + 0.5;
      if (type == SampleType::UInt8) {
        static_cast<std::uint8_t*>(out)[i] = static_cast<std::uint8_t>(v);
      } else {
        static_cast<std::uint16_t*>(out)[i] = static_cast<std::uint16_t>(v);
      }
    }
  }

  MemoryInput stream_;
  std::string label_;
  std::unique_ptr<Imf::MultiPartInputFile> multi_;
  std::unique_ptr<Imf::InputPart> part_;
  std::vector<ChannelOrder> channels_;
  int width_ = 0;
  int height_ = 0;
};

}  // namespace

std::unique_ptr<ImageReader> openExrImage(std::span<const std::uint8_t> bytes,
                                          const CheckedImageBytes& checked,
                                          const std::string& label, const ImageLimits& limits,
                                          ImageHeader& header) {
  auto reader = std::make_unique<ExrImageReader>(bytes, label);
  try {
    reader->open(checked, limits, header);
  } catch (const InputError&) { throw; } catch (const std::bad_alloc&) {
    throw;  // guardDecoding's "out of memory while decoding"
  } catch (const std::exception& e) {
    throw InputError(label + ": OpenEXR header unreadable: " + e.what());
  }
  return reader;
}

}  // namespace crossray
