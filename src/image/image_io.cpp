#include "image/image_io.hpp"

#include <OpenImageIO/filesystem.h>
#include <OpenImageIO/imageio.h>
#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cctype>
#include <cstdlib>
#include <cerrno>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <memory>
#include <mutex>

#include "image/display.hpp"
#include "image/file_format.hpp"
#include "math/errors.hpp"
#include "math/interrupts.hpp"
#include "texture/texture_format.hpp"
#include "math/input_files.hpp"
#include "version.hpp"


namespace crossray {
namespace fs = std::filesystem;
namespace {

enum class OutputKind { Exr, Png, Jpeg, Unknown };

std::string lowerExtension(const std::string& path) {
  std::string ext = fs::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext;
}

OutputKind outputKind(const std::string& path) {
  const std::string ext = lowerExtension(path);
  if (ext == ".exr") return OutputKind::Exr;
  if (ext == ".png") return OutputKind::Png;
  if (ext == ".jpg" || ext == ".jpeg") return OutputKind::Jpeg;
  return OutputKind::Unknown;
}

// Process-wide OIIO settings, made once before the first read.
void configureOiio() {
  static std::once_flag once;
  std::call_once(once, [] {
    // Only the reader we pick from the file's bytes may touch it; OIIO's default would hand
    // a file its named reader rejects to every other reader in turn.
    OIIO::attribute("try_all_readers", 0);
    // Readers that check sizes in open() use these; 1024 MB covers kMaxReadValues of any
    // pixel type up to 32-bit float.
    OIIO::attribute("limits:imagesize_MB", 1024);
    OIIO::attribute("limits:channels", kMaxReadChannels);
  });
}

std::string localDateTime() {
  const std::time_t now = std::time(nullptr);
  std::tm local{};
  localtime_r(&now, &local);
  char text[32];
  std::strftime(text, sizeof text, "%Y:%m:%d %H:%M:%S", &local);  // the TIFF/Exif form
  return text;
}

bool validMetadataName(const std::string& name) {
  return !name.empty() && std::all_of(name.begin(), name.end(), [](unsigned char c) {
    return std::isalnum(c) != 0 || c == '_';
  });
}

void setAttribute(OIIO::ImageSpec& spec, const std::string& name, const AttributeValue& value) {
  if (const auto* s = std::get_if<std::string>(&value)) {
    spec.attribute(name, *s);
  } else if (const auto* i = std::get_if<int>(&value)) {
    spec.attribute(name, *i);
  } else {
    spec.attribute(name, std::get<float>(value));
  }
}

void addCommonAttributes(OIIO::ImageSpec& spec, const WriteOptions& options) {
  spec.attribute("Software", std::string("crossray ") + kVersion);
  spec.attribute("DateTime", localDateTime());
  for (const Attribute& a : options.metadata) setAttribute(spec, "crossray:" + a.name, a.value);
}

void checkMetadata(const std::vector<Attribute>& metadata) {
  for (std::size_t i = 0; i < metadata.size(); ++i) {
    const std::string& name = metadata[i].name;
    if (!validMetadataName(name)) {
      throw InputError("metadata name '" + name + "' must be letters, digits and '_' only");
    }
    if (name == "colorSpace" || name == "display" || name == "view") {
      throw InputError("metadata name '" + name + "' is reserved (the writer sets crossray:" +
                       name + ")");
    }
    for (std::size_t k = 0; k < i; ++k) {
      if (metadata[k].name == name) throw InputError("metadata name '" + name + "' is repeated");
    }
  }
}

// What goes to OIIO: a spec and interleaved pixels in the spec's buffer format.
struct Encoded {
  OIIO::ImageSpec spec;
  OIIO::TypeDesc bufferType;
  std::vector<float> floats;
  std::vector<std::uint8_t> bytes;
  const void* data() const {
    return floats.empty() ? static_cast<const void*>(bytes.data()) : floats.data();
  }
};

Encoded encodeExr(const Image& image, const WriteOptions& options) {
  const std::vector<ImageChannel>& channels = image.channels();
  if (channels.empty()) throw InputError("cannot write an image without channels");
  const int count = static_cast<int>(channels.size());
  Encoded e;
  e.spec = OIIO::ImageSpec(image.width(), image.height(), count, OIIO::TypeFloat);
  e.bufferType = OIIO::TypeFloat;
  e.spec.channelnames.clear();
  // Data window at the image's origin inside a display window of the full frame.
  e.spec.x = image.originX();
  e.spec.y = image.originY();
  e.spec.full_x = 0;
  e.spec.full_y = 0;
  e.spec.full_width = image.fullWidth();
  e.spec.full_height = image.fullHeight();
  const bool half = options.precision == ExrPrecision::Half;
  for (int c = 0; c < count; ++c) {
    const std::string& name = channels[static_cast<std::size_t>(c)].name;
    e.spec.channelnames.push_back(name);
    if (name == "A") e.spec.alpha_channel = c;
    if (name == "Z") e.spec.z_channel = c;
    // Z and id stay float in half files (see ExrPrecision::Half).
    if (half) e.spec.channelformats.push_back(name == "Z" || name == "id" ? OIIO::TypeFloat
                                                                          : OIIO::TypeHalf);
  }
  e.spec.attribute("compression", half ? "piz" : "zip");
  e.spec.attribute("oiio:ColorSpace", "lin_rec709");
  e.spec.attribute("crossray:colorSpace", "lin_rec709");
  // The EXR standard attribute for the primaries: Rec.709 red, green, blue, D65 white (x, y).
  const float rec709[8] = {0.64f, 0.33f, 0.30f, 0.60f, 0.15f, 0.06f, 0.3127f, 0.3290f};
  e.spec.attribute("chromaticities", OIIO::TypeDesc(OIIO::TypeDesc::FLOAT, 8), rec709);
  addCommonAttributes(e.spec, options);

  const std::size_t pixels =
      static_cast<std::size_t>(image.width()) * static_cast<std::size_t>(image.height());
  e.floats.resize(pixels * channels.size());
  for (std::size_t c = 0; c < channels.size(); ++c) {
    const std::vector<float>& values = channels[c].values;
    for (std::size_t p = 0; p < pixels; ++p) e.floats[p * channels.size() + c] = values[p];
  }
  return e;
}

Encoded encodeDisplay(const Image& image, const WriteOptions& options, bool withAlpha) {
  const DisplayView dv = resolveDisplayView(options.display, options.view);
  Encoded e;
  const int count = withAlpha ? 4 : 3;
  e.spec = OIIO::ImageSpec(image.width(), image.height(), count, OIIO::TypeUInt8);
  e.bufferType = OIIO::TypeUInt8;
  e.spec.channelnames.assign({"R", "G", "B"});
  if (withAlpha) {
    e.spec.channelnames.push_back("A");
    e.spec.alpha_channel = 3;
    // toDisplay8 already un-premultiplied: OIIO must not divide by alpha a second time.
    e.spec.attribute("oiio:UnassociatedAlpha", 1);
  }
  e.spec.attribute("oiio:ColorSpace", displayColorSpace(dv));
  e.spec.attribute("crossray:display", dv.display);
  e.spec.attribute("crossray:view", dv.view);
  addCommonAttributes(e.spec, options);
  e.bytes = toDisplay8(image, dv, withAlpha);
  return e;
}

// Removes the temporary file unless the write got as far as renaming it.
class TemporaryFile {
 public:
  explicit TemporaryFile(fs::path path) : path_(std::move(path)) {}
  TemporaryFile(const TemporaryFile&) = delete;
  TemporaryFile& operator=(const TemporaryFile&) = delete;
  ~TemporaryFile() {
    if (!committed_) {
      std::error_code ignored;
      fs::remove(path_, ignored);
    }
  }
  const fs::path& path() const { return path_; }
  void commit() { committed_ = true; }

 private:
  fs::path path_;
  bool committed_ = false;
};

// Holds a temporary file's slot in the signal handlers' table for as long as it may exist.
class InterruptCleanup {
 public:
  explicit InterruptCleanup(const fs::path& path) : slot_(registerTemporaryFile(path.c_str())) {}
  ~InterruptCleanup() { releaseTemporaryFile(slot_); }
  InterruptCleanup(const InterruptCleanup&) = delete;
  InterruptCleanup& operator=(const InterruptCleanup&) = delete;

 private:
  int slot_;
};

fs::path temporaryPathFor(const fs::path& target) {
  static std::atomic<unsigned> counter{0};
  // Same folder (rename is atomic only within a file system), same extension (the type
  // stays recognizable if a crash leaves it behind), a leading dot to keep it out of ls.
  // (Appended piece by piece: GCC 12 warns falsely (-Wrestrict) on "." + std::string.)
  std::string name(".");
  name += target.stem().string();
  name += ".tmp-" + std::to_string(getpid()) + "-" + std::to_string(counter++);
  name += target.extension().string();
  return target.parent_path() / name;
}

// Encodes the file in memory. Writing through OIIO straight to disk is not safe: OIIO 2.4's
// PNG writer ignores failed writes (a full disk leaves a truncated file and no error), so
// OIIO only encodes and the bytes go to disk below, where every call is checked.
std::vector<unsigned char> encodeFile(const std::string& path, const Encoded& encoded) {
  auto failure = [&](const std::string& why) {
    return RenderError(path + ": cannot write the image: " + why);
  };
  std::vector<unsigned char> bytes;
  OIIO::Filesystem::IOVecOutput memory(bytes);
  try {
    std::unique_ptr<OIIO::ImageOutput> out = OIIO::ImageOutput::create(path);
    if (!out) throw failure(OIIO::geterror());
    if (!out->set_ioproxy(&memory) || !out->open(path, encoded.spec)) {
      throw failure(out->geterror());
    }
    if (!out->write_image(encoded.bufferType, encoded.data())) {
      const std::string why = out->geterror();
      out->close();
      throw failure(why);
    }
    if (!out->close()) throw failure(out->geterror());
  } catch (const std::bad_alloc&) {
    throw failure("out of memory");
  }
  return bytes;
}

// Writes all of `bytes` to an open file and flushes it to the disk, so the rename cannot
// expose a file whose data is still only in the page cache. Closes fd; returns errno or 0.
int writeAndClose(int fd, const std::vector<unsigned char>& bytes) {
  std::size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t n = ::write(fd, bytes.data() + done, bytes.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      const int error = n < 0 ? errno : EIO;
      ::close(fd);
      return error;
    }
    done += static_cast<std::size_t>(n);
  }
  if (::fsync(fd) != 0) {
    const int error = errno;
    ::close(fd);
    return error;
  }
  return ::close(fd) == 0 ? 0 : errno;
}

void syncFolder(const fs::path& folder) {
  const int fd = ::open(folder.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd < 0) return;  // best effort: the rename itself has happened
  ::fsync(fd);
  ::close(fd);
}

void writeBytesAtomically(const std::string& path, const std::vector<unsigned char>& bytes,
                          const char* what) {
  const fs::path target(path);
  const fs::path tmp = temporaryPathFor(target);
  auto failure = [&](const std::string& why) {
    return RenderError(path + ": cannot write the " + what + ": " + why);
  };
  // Registered before it exists, so a Ctrl-C or kill at any moment removes it (math/interrupts).
  const InterruptCleanup cleanup(tmp);
  // O_EXCL: never write into (or later delete) a file someone else made under this name.
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
  if (fd < 0) throw failure("creating " + tmp.string() + ": " + std::strerror(errno));
  TemporaryFile temporary(tmp);
  if (const int error = writeAndClose(fd, bytes); error != 0) {
    throw failure("writing " + tmp.string() + ": " + std::strerror(error));
  }
  std::error_code ec;
  fs::rename(tmp, target, ec);
  if (ec) throw failure("renaming " + tmp.string() + " over it: " + ec.message());
  temporary.commit();
  syncFolder(target.parent_path().empty() ? fs::path(".") : target.parent_path());
}

void writeAtomically(const std::string& path, const Encoded& encoded) {
  writeBytesAtomically(path, encodeFile(path, encoded), "image");
}

AttributeValue attributeValue(const OIIO::ParamValue& p) {
  const OIIO::TypeDesc type = p.type();
  if (type == OIIO::TypeString) return std::string(p.get_string());
  if (type == OIIO::TypeInt) return p.get_int();
  if (type == OIIO::TypeFloat) return p.get_float();
  return std::string(p.get_string());  // any other type as text
}

void checkBudget(const std::string& path, const char* what, std::uint64_t width,
                 std::uint64_t height, std::uint64_t channels, std::uint64_t maxValues) {
  if (width == 0 || height == 0 || channels == 0) {
    throw InputError(path + ": " + what + " declares an empty size (" + std::to_string(width) +
                     " x " + std::to_string(height) + " x " + std::to_string(channels) +
                     " channels)");
  }
  // Each factor is bounded first, so the product cannot overflow 64 bits.
  if (width > kMaxImageDimension || height > kMaxImageDimension ||
      channels > kMaxReadChannels || width * height * channels > maxValues) {
    throw InputError(path + ": " + what + " declares " + std::to_string(width) + " x " +
                     std::to_string(height) + " x " + std::to_string(channels) +
                     " channels, over the read budget of " + std::to_string(maxValues) +
                     " values (at most " + std::to_string(kMaxImageDimension) +
                     " per side, " + std::to_string(kMaxReadChannels) + " channels)");
  }
}

ImageFileFormat sniffFile(const std::string& path) {
  requireRegularFile(path, path);
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path + ": cannot open: " + std::strerror(errno));
  std::uint8_t head[16] = {};
  in.read(reinterpret_cast<char*>(head), sizeof head);
  const ImageFileFormat format =
      sniffImageFormat(std::span(head, static_cast<std::size_t>(in.gcount())));
  if (format == ImageFileFormat::Unknown) {
    throw InputError(path + ": not an OpenEXR, PNG, JPEG or Radiance HDR file");
  }
  return format;
}

Image readWithOiio(const std::string& path, ImageFileFormat format, std::uint64_t maxValues) {
  std::unique_ptr<OIIO::ImageInput> in = OIIO::ImageInput::create(oiioFormatName(format));
  if (!in) throw InputError(path + ": " + OIIO::geterror());
  OIIO::ImageSpec config;
  config.attribute("oiio:UnassociatedAlpha", 1);  // values as stored, no premultiplication
  OIIO::ImageSpec spec;
  if (!in->open(path, spec, config)) throw InputError(path + ": " + in->geterror());
  if (spec.deep) throw InputError(path + ": deep images are not supported");
  if (spec.depth > 1) throw InputError(path + ": volume images are not supported");
  checkBudget(path, "image", static_cast<std::uint64_t>(std::max(spec.width, 0)),
              static_cast<std::uint64_t>(std::max(spec.height, 0)),
              static_cast<std::uint64_t>(std::max(spec.nchannels, 0)), maxValues);
  if (spec.tile_width > 0) {
    // Readers allocate a whole tile at a time: a crafted 3604866 x 256 tile on a 64 x 64
    // image costs seconds and gigabytes before the read fails.
    checkBudget(path, "tile", static_cast<std::uint64_t>(std::max(spec.tile_width, 0)),
                static_cast<std::uint64_t>(std::max(spec.tile_height, 0)) *
                    static_cast<std::uint64_t>(std::max(spec.tile_depth, 1)),
                static_cast<std::uint64_t>(spec.nchannels), maxValues);
  }
  // The data window relative to the display window's corner (OIIO reports both absolute).
  const std::int64_t originX = std::int64_t{spec.x} - spec.full_x;
  const std::int64_t originY = std::int64_t{spec.y} - spec.full_y;
  if (spec.full_width < 1 || spec.full_height < 1 || spec.full_width > kMaxImageDimension ||
      spec.full_height > kMaxImageDimension || std::abs(originX) > kMaxImageDimension ||
      std::abs(originY) > kMaxImageDimension) {
    throw InputError(path + ": display window " + std::to_string(spec.full_width) + " x " +
                     std::to_string(spec.full_height) + " with the data at (" +
                     std::to_string(originX) + ", " + std::to_string(originY) +
                     ") is outside the supported range");
  }
  const std::size_t channels = static_cast<std::size_t>(spec.nchannels);
  const std::size_t pixels =
      static_cast<std::size_t>(spec.width) * static_cast<std::size_t>(spec.height);
  std::vector<float> pixelsRead(pixels * channels);
  if (!in->read_image(0, 0, 0, spec.nchannels, OIIO::TypeFloat, pixelsRead.data())) {
    throw InputError(path + ": " + in->geterror());
  }
  in->close();

  Image image = Image::withoutChannels(spec.width, spec.height);
  image.setFrame(static_cast<int>(originX), static_cast<int>(originY), spec.full_width,
                 spec.full_height);
  for (std::size_t c = 0; c < channels; ++c) {
    std::string name = c < spec.channelnames.size() ? spec.channelnames[c] : std::string();
    if (name.empty()) name = "channel" + std::to_string(c);
    if (image.findChannel(name) != nullptr) {
      throw InputError(path + ": channel name '" + name + "' appears twice");
    }
    ImageChannel& channel = image.addChannel(std::move(name));
    for (std::size_t p = 0; p < pixels; ++p) channel.values[p] = pixelsRead[p * channels + c];
  }
  for (const OIIO::ParamValue& p : spec.extra_attribs) {
    image.attributes.push_back({p.name().string(), attributeValue(p)});
  }
  return image;
}

}  // namespace

void validateOutputPath(const std::string& path) {
  if (path.empty()) throw InputError("output path is empty");
  if (outputKind(path) == OutputKind::Unknown) {
    const std::string ext = fs::path(path).extension().string();
    const std::string what =
        ext.empty() ? std::string("no extension") : "unknown extension '" + ext + "'";
    throw InputError("output file '" + path + "': " + what +
                     " (crossray writes .exr, .png, .jpg, .jpeg)");
  }
  std::error_code ec;
  if (fs::is_directory(path, ec)) throw InputError("output file '" + path + "' is a folder");
  const fs::path folder = fs::path(path).parent_path().empty() ? fs::path(".")
                                                               : fs::path(path).parent_path();
  if (!fs::is_directory(folder, ec)) {
    throw InputError("output folder '" + folder.string() + "' does not exist");
  }
  if (::access(folder.c_str(), W_OK | X_OK) != 0) {
    throw InputError("output folder '" + folder.string() + "' is not writable: " +
                     std::strerror(errno));
  }
}

void writeImage(const std::string& path, const Image& image, const WriteOptions& options) {
  validateOutputPath(path);
  checkMetadata(options.metadata);
  const OutputKind kind = outputKind(path);
  const Encoded encoded = kind == OutputKind::Exr
                              ? encodeExr(image, options)
                              : encodeDisplay(image, options, kind == OutputKind::Png && options.displayAlpha);
  writeAtomically(path, encoded);
}

std::vector<unsigned char> encodeDisplayPng(const Image& image, const WriteOptions& options) {
  checkMetadata(options.metadata);
  // The name only selects OIIO's PNG writer: the bytes stay in memory.
  return encodeFile("embedded.png", encodeDisplay(image, options, options.displayAlpha));
}

void writeFileAtomically(const std::string& path, const std::vector<unsigned char>& bytes) {
  writeBytesAtomically(path, bytes, "file");
}

// The texture layer's checks of the bytes (texture/texture_format.hpp) before OIIO opens the
// file: OpenEXR part headers (crafted data windows, tiles and channel lists cost OpenEXR
// seconds and gigabytes inside open()), PNG chunks (OIIO 2.4.7's PNG reader leaks on a
// truncated file), the JPEG frame and the HDR resolution line. One set of checks for every
// image crossray reads.
void precheckBytes(const std::string& path, std::uint64_t maxValues) {
  std::error_code ec;
  const std::uintmax_t size = fs::file_size(path, ec);
  if (ec) throw InputError(path + ": cannot read: " + ec.message());
  TextureLimits limits;
  limits.maxDimension = kMaxImageDimension;
  limits.maxBytes = 4 * maxValues;  // the decoded float values
  // Compressed pixels are smaller than the decoded ones; anything larger is not an image
  // this budget can hold.
  if (size > limits.maxBytes + (std::uintmax_t{1} << 20)) {
    throw InputError(path + ": " + std::to_string(size) + " bytes, more than an image within the read budget");
  }
  std::vector<std::uint8_t> bytes(static_cast<std::size_t>(size));
  std::ifstream in(path, std::ios::binary);
  if (!in.read(reinterpret_cast<char*>(bytes.data()), static_cast<std::streamsize>(size))) {
    throw InputError(path + ": read error");
  }
  checkImageBytes(bytes, path, limits);
}

Image readImage(const std::string& path, std::uint64_t maxValues) {
  configureOiio();
  const ImageFileFormat format = sniffFile(path);
  try {
    const DeclaredSize declared = precheckHeader(path, format);
    if (declared.width != 0) {
      checkBudget(path, "image", declared.width, declared.height, declared.channels, maxValues);
    }
    precheckBytes(path, maxValues);
    return readWithOiio(path, format, maxValues);
  } catch (const InputError&) {
    throw;
  } catch (const std::exception& e) {
    // OpenEXR and others throw std::bad_alloc or std::length_error for absurd headers.
    throw InputError(path + ": " + e.what());
  }
}

}  // namespace crossray
