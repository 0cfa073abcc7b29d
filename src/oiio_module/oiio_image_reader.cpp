#include "oiio_module/oiio_module.hpp"

#include <OpenImageIO/filesystem.h>
#include <OpenImageIO/imageio.h>

#include <algorithm>
#include <mutex>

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

class OiioImageReader : public ImageReader {
 public:
  OiioImageReader(std::span<const std::uint8_t> bytes, const std::string& fileLabel,
                  std::string formatName)
      : memory_(bytes.data(), bytes.size()), label_(fileLabel), format_(std::move(formatName)) {}

  void open(ImageFileFormat fileFormat) {
    in_ = OIIO::ImageInput::create(std::string(oiioPluginName(fileFormat)));
    if (!in_) throw InputError(label_ + ": " + OIIO::geterror());
    OIIO::ImageSpec config;
    config.attribute("oiio:UnassociatedAlpha", 1);  // values as stored, never premultiplied
    config.attribute("oiio:ioproxy", OIIO::TypeDesc::PTR, &proxy_);
    if (!in_->open(label_, spec_, config) || in_->has_error()) throw failure("header unreadable");
  }

  const OIIO::ImageSpec& spec() const { return spec_; }
  const std::string& format() const { return format_; }

  StoredSamples storedSamples(int channels) const override {
    // A file whose channels differ in type is read as float (OIIO's widest type).
    const OIIO::TypeDesc type = spec_.format;
    for (int c = 0; c < channels && c < static_cast<int>(spec_.channelformats.size()); ++c) {
      if (spec_.channelformats[static_cast<std::size_t>(c)] != type) return StoredSamples::Float;
    }
    if (type == OIIO::TypeDesc::UINT8) return StoredSamples::UInt8;
    if (type == OIIO::TypeDesc::UINT16) return StoredSamples::UInt16;
    if (type.basetype == OIIO::TypeDesc::HALF || type.basetype == OIIO::TypeDesc::FLOAT ||
        type.basetype == OIIO::TypeDesc::DOUBLE) {
      return StoredSamples::Float;
    }
    return StoredSamples::OtherInteger;
  }

  void read(int channels, SampleType type, void* out) override {
    const OIIO::TypeDesc readType = type == SampleType::UInt8    ? OIIO::TypeDesc::UINT8
                                    : type == SampleType::UInt16 ? OIIO::TypeDesc::UINT16
                                                                 : OIIO::TypeDesc::FLOAT;
    if (!in_->read_image(0, 0, 0, channels, readType, out) || in_->has_error()) {
      throw failure("pixels unreadable");
    }
    if (!in_->close() || in_->has_error()) throw failure("close failed");
  }

 private:
  InputError failure(const std::string& what) const {
    std::string why = in_->geterror();
    if (why.empty()) why = OIIO::geterror();
    if (why.empty()) why = "no reason given";
    return InputError(label_ + ": " + format_ + " " + what + ": " + why);
  }

  OIIO::Filesystem::IOMemReader memory_;
  OIIO::Filesystem::IOProxy* proxy_ = &memory_;
  std::unique_ptr<OIIO::ImageInput> in_;
  OIIO::ImageSpec spec_;
  std::string label_;
  std::string format_;  // "PNG", ... for messages
};

}  // namespace

std::unique_ptr<ImageReader> openOiioImage(std::span<const std::uint8_t> bytes,
                                           const CheckedImageBytes& checked,
                                           const std::string& label, const ImageLimits& limits,
                                           ImageHeader& header) {
  configureOiio();
  auto reader =
      std::make_unique<OiioImageReader>(bytes, label, std::string(imageFormatName(checked.format)));
  reader->open(checked.format);
  const OIIO::ImageSpec& spec = reader->spec();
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
    throw InputError(label + ": " + reader->format() + " header declares " +
                     std::to_string(checked.width) + " x " + std::to_string(checked.height) +
                     " but decodes as " + std::to_string(spec.width) + " x " +
                     std::to_string(spec.height));
  }
  header.width = spec.width;
  header.height = spec.height;
  header.channels = spec.nchannels;
  header.x = spec.x;
  header.y = spec.y;
  header.fullX = spec.full_x;
  header.fullY = spec.full_y;
  header.fullWidth = spec.full_width;
  header.fullHeight = spec.full_height;
  header.channelNames.assign(spec.channelnames.begin(), spec.channelnames.end());
  for (const OIIO::ParamValue& p : spec.extra_attribs) {
    header.attributes.emplace_back(p.name().string(), attributeValue(p));
  }
  return reader;
}

void clearOiioError() { OIIO::geterror(); }

}  // namespace crossray
