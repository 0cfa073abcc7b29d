#include "input/image_decode.hpp"

#include <atomic>
#include <new>

#include "input/exr_decode.hpp"
#include "input/image_reader.hpp"
#include "math/errors.hpp"
#include "math/modules.hpp"

namespace crossray {
namespace {

std::atomic<const OiioReaderModule*> loadedOiio{nullptr};  // once the module is open

// The OIIO readers, from the module opened on the first call (image_reader.hpp).
const OiioReaderModule& oiioReaderModule() {
  static const OiioReaderModule& module = []() -> const OiioReaderModule& {
    const OiioReaderModule& m =
        moduleTable<OiioReaderModule>(kOiioModuleFile, kOiioReaderModuleEntry);
    loadedOiio.store(&m);
    return m;
  }();
  return module;
}

void clearDecoderError() {
  if (const OiioReaderModule* m = loadedOiio.load()) m->clearError();
}

}  // namespace

ImageDecoder::ImageDecoder(std::span<const std::uint8_t> input, const CheckedImageBytes& checked,
                           const std::string& label, const ImageLimits& limits) {
  const std::span<const std::uint8_t> bytes =
      checked.rewritten.empty() ? input : std::span<const std::uint8_t>(checked.rewritten);
  // crossray's own format through OpenEXR itself; the others through OIIO's readers.
  reader_ = checked.format == ImageFileFormat::OpenExr
                ? openExrImage(bytes, checked, label, limits, header_)
                : oiioReaderModule().open(bytes, checked, label, limits, header_);
}

ImageDecoder::~ImageDecoder() = default;

StoredSamples ImageDecoder::storedSamples(int channels) const {
  return reader_->storedSamples(channels);
}

void ImageDecoder::read(int channels, SampleType type, void* out) {
  reader_->read(channels, type, out);
}

void guardDecoding(const std::string& label, const std::function<void()>& decode) {
  try {
    decode();
  } catch (const InputError&) { throw; } catch (const RenderError&) {
    throw;  // a decoder module that cannot be loaded is no fault of the file
  } catch (const std::bad_alloc&) {
    clearDecoderError();  // leave no stale message for the next read
    throw InputError(label + ": out of memory while decoding");
  } catch (const std::exception& e) {
    clearDecoderError();
    throw InputError(label + ": " + e.what());
  } catch (...) {
    clearDecoderError();
    throw InputError(label + ": unknown error while decoding");
  }
}

}  // namespace crossray
