#include "input/image_decode.hpp"

#include <OpenImageIO/filesystem.h>
#include <OpenImageIO/imageio.h>

#include <algorithm>
#include <mutex>
#include <new>

#include "math/errors.hpp"

namespace crossray {
namespace {

constexpr int kMaxChannels = 1024;  // as checkDeclaredSize

// Process-wide OIIO settings, made once before the first read.
void configureOiio() {
  static std::once_flag once;
  std::call_once(once, [] {
    // Only the reader picked from the bytes may see them; OIIO's default would hand bytes its
    // named reader rejects to every other reader in turn.
    OIIO::attribute("try_all_readers", 0);
    // Readers that check sizes in open() use these; 1024 MB covers the default ImageLimits
    // of any pixel type up to 32-bit float.
    OIIO::attribute("limits:imagesize_MB", 1024);
    OIIO::attribute("limits:channels", kMaxChannels);
  });
}

// The largest per-channel size in bytes of the file's own sample types.
std::uint64_t nativeValueBytes(const OIIO::ImageSpec& spec) {
  std::uint64_t size = spec.format.size();
  for (const OIIO::TypeDesc& t : spec.channelformats) {
    size = std::max<std::uint64_t>(size, t.size());
  }
  return std::max<std::uint64_t>(size, 1);
}

std::variant<std::string, int, float> attributeValue(const OIIO::ParamValue& p) {
  const OIIO::TypeDesc type = p.type();
  if (type == OIIO::TypeString) return std::string(p.get_string());
  if (type == OIIO::TypeInt) return p.get_int();
  if (type == OIIO::TypeFloat) return p.get_float();
  return std::string(p.get_string());  // any other type as text
}

}  // namespace

struct ImageDecoder::Reader {
  Reader(std::span<const std::uint8_t> bytes, const std::string& fileLabel, std::string formatName)
      : memory(bytes.data(), bytes.size()), label(fileLabel), format(std::move(formatName)) {}

  InputError failure(const std::string& what) const {
    std::string why = in->geterror();
    if (why.empty()) why = OIIO::geterror();
    if (why.empty()) why = "no reason given";
    return InputError(label + ": " + format + " " + what + ": " + why);
  }

  OIIO::Filesystem::IOMemReader memory;
  OIIO::Filesystem::IOProxy* proxy = &memory;
  std::unique_ptr<OIIO::ImageInput> in;
  OIIO::ImageSpec spec;
  std::string label;
  std::string format;  // "PNG", ... for messages
};

ImageDecoder::ImageDecoder(std::span<const std::uint8_t> input, const CheckedImageBytes& checked,
                           const std::string& label, const ImageLimits& limits) {
  configureOiio();
  const std::span<const std::uint8_t> bytes =
      checked.rewritten.empty() ? input : std::span<const std::uint8_t>(checked.rewritten);
  reader_ = std::make_unique<Reader>(bytes, label, std::string(imageFormatName(checked.format)));
  Reader& r = *reader_;
  r.in = OIIO::ImageInput::create(std::string(oiioPluginName(checked.format)));
  if (!r.in) throw InputError(label + ": " + OIIO::geterror());
  OIIO::ImageSpec config;
  config.attribute("oiio:UnassociatedAlpha", 1);  // values as stored, never premultiplied
  config.attribute("oiio:ioproxy", OIIO::TypeDesc::PTR, &r.proxy);
  if (!r.in->open(label, r.spec, config) || r.in->has_error()) {
    throw r.failure("header unreadable");
  }
  const OIIO::ImageSpec& spec = r.spec;
  if (spec.deep) throw InputError(label + ": deep images are not supported");
  if (spec.depth > 1) throw InputError(label + ": volume images are not supported");
  const auto dim = [](int v) { return static_cast<std::uint64_t>(std::max(v, 0)); };
  checkDeclaredSize(label, "image", dim(spec.width), dim(spec.height),
                    std::max<std::uint64_t>(dim(spec.nchannels), 4), sizeof(float), limits);
  checkDeclaredSize(label, "image", dim(spec.width), dim(spec.height), dim(spec.nchannels),
                    nativeValueBytes(spec), limits);
  if (spec.tile_width > 0) {
    // Readers allocate whole tiles: a crafted 3604866 x 256 tile of a 64 x 64 image costs
    // seconds and gigabytes before the read fails.
    const std::uint64_t tileRows =
        dim(spec.tile_height) * std::max<std::uint64_t>(dim(spec.tile_depth), 1);
    checkDeclaredSize(label, "tile", dim(spec.tile_width), tileRows, dim(spec.nchannels),
                      std::max<std::uint64_t>(nativeValueBytes(spec), sizeof(float)), limits);
  }
  if (checked.width != 0 &&
      (checked.width != dim(spec.width) || checked.height != dim(spec.height))) {
    throw InputError(label + ": " + r.format + " header declares " + std::to_string(checked.width) +
                     " x " + std::to_string(checked.height) + " but decodes as " +
                     std::to_string(spec.width) + " x " + std::to_string(spec.height));
  }
  header_.width = spec.width;
  header_.height = spec.height;
  header_.channels = spec.nchannels;
  header_.x = spec.x;
  header_.y = spec.y;
  header_.fullX = spec.full_x;
  header_.fullY = spec.full_y;
  header_.fullWidth = spec.full_width;
  header_.fullHeight = spec.full_height;
  header_.channelNames.assign(spec.channelnames.begin(), spec.channelnames.end());
  for (const OIIO::ParamValue& p : spec.extra_attribs) {
    header_.attributes.emplace_back(p.name().string(), attributeValue(p));
  }
}

ImageDecoder::~ImageDecoder() = default;

StoredSamples ImageDecoder::storedSamples(int channels) const {
  const OIIO::ImageSpec& spec = reader_->spec;
  // A file whose channels differ in type is read as float (OIIO's widest type).
  const OIIO::TypeDesc type = spec.format;
  for (int c = 0; c < channels && c < static_cast<int>(spec.channelformats.size()); ++c) {
    if (spec.channelformats[static_cast<std::size_t>(c)] != type) return StoredSamples::Float;
  }
  if (type == OIIO::TypeDesc::UINT8) return StoredSamples::UInt8;
  if (type == OIIO::TypeDesc::UINT16) return StoredSamples::UInt16;
  if (type.basetype == OIIO::TypeDesc::HALF || type.basetype == OIIO::TypeDesc::FLOAT ||
      type.basetype == OIIO::TypeDesc::DOUBLE) {
    return StoredSamples::Float;
  }
  return StoredSamples::OtherInteger;
}

void ImageDecoder::read(int channels, SampleType type, void* out) {
  Reader& r = *reader_;
  const OIIO::TypeDesc readType = type == SampleType::UInt8    ? OIIO::TypeDesc::UINT8
                                  : type == SampleType::UInt16 ? OIIO::TypeDesc::UINT16
                                                               : OIIO::TypeDesc::FLOAT;
  if (!r.in->read_image(0, 0, 0, channels, readType, out) || r.in->has_error()) {
    throw r.failure("pixels unreadable");
  }
  if (!r.in->close() || r.in->has_error()) throw r.failure("close failed");
}

void guardDecoding(const std::string& label, const std::function<void()>& decode) {
  try {
    decode();
  } catch (const InputError&) { throw; } catch (const std::bad_alloc&) {
    OIIO::geterror();  // leave no stale message for the next read
    throw InputError(label + ": out of memory while decoding");
  } catch (const std::exception& e) {
    OIIO::geterror();
    throw InputError(label + ": " + e.what());
  } catch (...) {
    OIIO::geterror();
    throw InputError(label + ": unknown error while decoding");
  }
}

}  // namespace crossray
