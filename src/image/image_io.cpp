#include "image/image_io.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cctype>
#include <cerrno>
#include <charconv>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <memory>

#include "image/cryptomatte.hpp"
#include "image/display.hpp"
#include "image/display_module.hpp"
#include "image/exr_file.hpp"
#include "input/file_read.hpp"
#include "input/image_decode.hpp"
#include "math/errors.hpp"
#include "math/interrupts.hpp"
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

// The 16 numbers row by row, ", " between them, each the shortest text that reads back as the
// same float.
std::string matrixText(const MatrixAttribute& m) {
  std::string text;
  for (const float v : m.value) {
    char number[32];
    const auto [end, error] = std::to_chars(number, number + sizeof number, v);
    if (!text.empty()) text += ", ";
    text.append(number, end);
  }
  return text;
}

// Every file's attributes: Software, DateTime and the caller's metadata.
std::vector<Attribute> commonAttributes(const WriteOptions& options) {
  std::vector<Attribute> attributes{{"Software", std::string("crossray ") + kVersion},
                                    {"DateTime", localDateTime()}};
  for (const Attribute& a : options.metadata) attributes.push_back({"crossray:" + a.name, a.value});
  return attributes;
}

void checkMetadata(const WriteOptions& options) {
  const std::vector<Attribute>& metadata = options.metadata;
  for (std::size_t i = 0; i < metadata.size(); ++i) {
    const std::string& name = metadata[i].name;
    if (!validMetadataName(name)) {
      throw InputError("metadata name '" + name + "' must be letters, digits and '_' only");
    }
    if (name == "colorSpace" || name == "display" || name == "view" || name == "exposure") {
      throw InputError("metadata name '" + name +
                       "' is reserved (the writer sets crossray:" + name + ")");
    }
    for (std::size_t k = 0; k < i; ++k) {
      if (metadata[k].name == name) throw InputError("metadata name '" + name + "' is repeated");
    }
  }
  for (std::size_t i = 0; i < options.matrices.size(); ++i) {
    const std::string& name = options.matrices[i].name;
    if (!validMetadataName(name)) {
      throw InputError("matrix attribute name '" + name + "' must be letters, digits and '_' only");
    }
    for (std::size_t k = 0; k < i; ++k) {
      if (options.matrices[k].name == name) {
        throw InputError("matrix attribute name '" + name + "' is repeated");
      }
    }
  }
}

// The EXR file: half channels and compression by the precision, every file's attributes plus
// crossray:colorSpace (OIIO 2.4 kept oiio:ColorSpace out of EXR headers).
std::vector<unsigned char> encodeExrFile(const std::string& path, const Image& image,
                                         const WriteOptions& options) {
  const bool half = options.precision == ExrPrecision::Half;
  std::vector<std::string> halfChannels;
  for (const ImageChannel& c : image.channels()) {
    // Z, id and Cryptomatte stay float in half files (see ExrPrecision::Half).
    if (half && c.name != "Z" && c.name != "id" && !isCryptomatteChannel(c.name)) {
      halfChannels.push_back(c.name);
    }
  }
  std::vector<Attribute> attributes = commonAttributes(options);
  attributes.push_back({"crossray:colorSpace", std::string("lin_rec709")});
  attributes.insert(attributes.end(), options.exrAttributes.begin(), options.exrAttributes.end());
  const ExrCompression compression =
      options.compression.value_or(half ? ExrCompression::Piz : ExrCompression::Zip);
  try {
    return encodeExr(image, compression, halfChannels, attributes, options.matrices,
                     options.threads);
  } catch (const InputError&) { throw; } catch (const std::bad_alloc&) {
    throw RenderError(path + ": cannot write the image: out of memory");
  } catch (const std::exception& e) {
    throw RenderError(path + ": cannot write the image: " + e.what());
  }
}

DisplayPixels encodeDisplay(const Image& image, const WriteOptions& options, bool withAlpha) {
  const DisplayView dv = resolveDisplayView(options.display, options.view);
  DisplayPixels e;
  e.width = image.width();
  e.height = image.height();
  e.channels = withAlpha ? 4 : 3;
  e.attributes.push_back({"oiio:ColorSpace", displayColorSpace(dv)});
  e.attributes.push_back({"crossray:display", dv.display});
  e.attributes.push_back({"crossray:view", dv.view});
  e.attributes.push_back({"crossray:exposure", options.exposure});
  for (Attribute& a : commonAttributes(options)) e.attributes.push_back(std::move(a));
  for (const MatrixAttribute& m : options.matrices) e.attributes.push_back({m.name, matrixText(m)});
  e.values = toDisplay8(image, dv, withAlpha, options.exposure);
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

// The data window (ImageDecoder reads it) placed in the display window: the image's frame.
Image readPixels(const std::string& path, ImageDecoder& decoder) {
  const ImageHeader& h = decoder.header();
  // The data window relative to the display window's corner (OIIO reports both absolute).
  const std::int64_t originX = std::int64_t{h.x} - h.fullX;
  const std::int64_t originY = std::int64_t{h.y} - h.fullY;
  if (h.fullWidth < 1 || h.fullHeight < 1 || h.fullWidth > kMaxImageDimension ||
      h.fullHeight > kMaxImageDimension || std::abs(originX) > kMaxImageDimension ||
      std::abs(originY) > kMaxImageDimension) {
    throw InputError(path + ": display window " + std::to_string(h.fullWidth) + " x " +
                     std::to_string(h.fullHeight) + " with the data at (" +
                     std::to_string(originX) + ", " + std::to_string(originY) +
                     ") is outside the supported range");
  }
  const std::size_t channels = static_cast<std::size_t>(h.channels);
  const std::size_t pixels = static_cast<std::size_t>(h.width) * static_cast<std::size_t>(h.height);
  std::vector<float> pixelsRead(pixels * channels);
  decoder.read(h.channels, SampleType::Float, pixelsRead.data());

  Image image = Image::withoutChannels(h.width, h.height);
  image.setFrame(static_cast<int>(originX), static_cast<int>(originY), h.fullWidth, h.fullHeight);
  for (std::size_t c = 0; c < channels; ++c) {
    std::string name = c < h.channelNames.size() ? h.channelNames[c] : std::string();
    if (name.empty()) name = "channel" + std::to_string(c);
    if (image.findChannel(name) != nullptr) {
      throw InputError(path + ": channel name '" + name + "' appears twice");
    }
    ImageChannel& channel = image.addChannel(std::move(name));
    for (std::size_t p = 0; p < pixels; ++p) channel.values[p] = pixelsRead[p * channels + c];
  }
  for (const auto& [name, value] : h.attributes) image.attributes.push_back({name, value});
  image.storedTypes = h.channelTypes;
  for (const auto& [name, value] : h.matrices) image.matrices.push_back({name, value});
  return image;
}

}  // namespace

bool isDisplayImagePath(const std::string& path) {
  const OutputKind kind = outputKind(path);
  return kind == OutputKind::Png || kind == OutputKind::Jpeg;
}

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
  const fs::path folder =
      fs::path(path).parent_path().empty() ? fs::path(".") : fs::path(path).parent_path();
  if (!fs::is_directory(folder, ec)) {
    throw InputError("output folder '" + folder.string() + "' does not exist");
  }
  if (::access(folder.c_str(), W_OK | X_OK) != 0) {
    throw InputError("output folder '" + folder.string() +
                     "' is not writable: " + std::strerror(errno));
  }
}

void writeImage(const std::string& path, const Image& image, const WriteOptions& options) {
  validateOutputPath(path);
  checkMetadata(options);
  const OutputKind kind = outputKind(path);
  const std::vector<unsigned char> bytes =
      kind == OutputKind::Exr ? encodeExrFile(path, image, options)
      : kind == OutputKind::Png
          ? displayModule().encodePng(path, encodeDisplay(image, options, options.displayAlpha))
          : oiioWriterModule().encode(path, encodeDisplay(image, options, false));
  writeBytesAtomically(path, bytes, "image");
}

void writeFileAtomically(const std::string& path, const std::vector<unsigned char>& bytes) {
  writeBytesAtomically(path, bytes, "file");
}

Image readImage(const std::string& path, std::uint64_t maxValues) {
  ImageLimits limits;
  limits.maxDimension = kMaxImageDimension;
  limits.maxBytes = 4 * maxValues;  // the decoded float values
  Image image;
  guardDecoding(path, [&] {
    // Compressed pixels are smaller than the decoded ones; a larger file is not an image this
    // budget can hold.
    const std::vector<std::uint8_t> bytes =
        readFileBytes(path, path, limits.maxBytes + (std::uint64_t{1} << 20));
    // The file's attributes are part of what is read: its metadata is validated, not removed.
    const CheckedImageBytes checked = checkImageBytes(bytes, path, limits, ImageMetadata::Keep);
    ImageDecoder decoder(bytes, checked, path, limits);
    image = readPixels(path, decoder);
  });
  return image;
}

}  // namespace crossray
