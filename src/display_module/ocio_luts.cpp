// The shipped config's LUT files, compiled in: each is the Resolve .cube text
// tools/make-ocio-luts writes (comments, TITLE, LUT_3D_SIZE, DOMAIN_MIN 0 0 0, DOMAIN_MAX 1 1 1,
// then size^3 lines of R G B with red changing fastest), read here into the Lut3DTransform OCIO's
// own .cube reader makes of the same file, so the built-in config and $OCIO=ocio/config.ocio
// give the same pixels.
#include <charconv>
#include <cstring>
#include <string_view>

#include "display_module/display_module.hpp"
#include "math/errors.hpp"

namespace crossray {
extern const char* const kShippedPbrNeutralLut;

namespace OCIO = OCIO_NAMESPACE;
namespace {

struct ShippedLut {
  const char* name;  // the FileTransform's src in ocio/config.ocio
  const char* text;
};

const ShippedLut kShippedLuts[] = {
    {"khronos_pbr_neutral_srgb.cube", kShippedPbrNeutralLut},
};

RenderError malformed(const char* name, int line, const std::string& why) {
  return RenderError(std::string("the built-in OCIO LUT ") + name + ", line " +
                     std::to_string(line) + ": " + why);
}

// The numbers of one line, exactly `count` of them (floats as OCIO reads them: the nearest).
bool readNumbers(std::string_view line, float* values, int count) {
  const char* p = line.data();
  const char* end = p + line.size();
  for (int i = 0; i < count; ++i) {
    while (p < end && *p == ' ') ++p;
    const auto [stop, error] = std::from_chars(p, end, values[i]);
    if (error != std::errc()) return false;
    p = stop;
  }
  while (p < end && *p == ' ') ++p;
  return p == end;
}

OCIO::Lut3DTransformRcPtr parseCube(const ShippedLut& lut) {
  std::string_view text(lut.text);
  OCIO::Lut3DTransformRcPtr transform;
  unsigned long size = 0, next = 0;
  int lineNumber = 0;
  while (!text.empty()) {
    const std::size_t cut = text.find('\n');
    const std::string_view line = text.substr(0, cut);
    text = cut == std::string_view::npos ? std::string_view() : text.substr(cut + 1);
    ++lineNumber;
    if (line.empty() || line[0] == '#' || line.starts_with("TITLE ")) continue;
    float v[3];
    if (line.starts_with("LUT_3D_SIZE ")) {
      const std::string_view number = line.substr(12);
      const auto [stop, error] =
          std::from_chars(number.data(), number.data() + number.size(), size);
      if (error != std::errc() || stop != number.data() + number.size() || size < 2 || size > 129 ||
          transform) {
        throw malformed(lut.name, lineNumber, "bad LUT_3D_SIZE");
      }
      transform = OCIO::Lut3DTransform::Create(static_cast<unsigned long>(size));
      transform->setFileOutputBitDepth(OCIO::BIT_DEPTH_F32);
    } else if (line.starts_with("DOMAIN_MIN ") || line.starts_with("DOMAIN_MAX ")) {
      const float bound = line[8] == 'I' ? 0.0f : 1.0f;
      if (!readNumbers(line.substr(11), v, 3) || v[0] != bound || v[1] != bound || v[2] != bound) {
        throw malformed(lut.name, lineNumber, "only the domain [0, 1] is supported");
      }
    } else {
      if (!transform || next >= size * size * size || !readNumbers(line, v, 3)) {
        throw malformed(lut.name, lineNumber, "expected three numbers of the LUT");
      }
      transform->setValue(next % size, next / size % size, next / (size * size), v[0], v[1], v[2]);
      ++next;
    }
  }
  if (!transform || next != size * size * size) throw malformed(lut.name, lineNumber, "truncated");
  return transform;
}

// Parsed once per process: the LUTs are the module's constants.
OCIO::ConstLut3DTransformRcPtr shippedLut(const std::string& name) {
  static const std::vector<OCIO::ConstLut3DTransformRcPtr> parsed = [] {
    std::vector<OCIO::ConstLut3DTransformRcPtr> luts;
    for (const ShippedLut& lut : kShippedLuts) luts.push_back(parseCube(lut));
    return luts;
  }();
  for (std::size_t i = 0; i < std::size(kShippedLuts); ++i) {
    if (name == kShippedLuts[i].name) return parsed[i];
  }
  throw RenderError("the built-in OCIO config names the LUT file '" + name +
                    "', which is not compiled in");
}

}  // namespace

OCIO::ConstTransformRcPtr withShippedLuts(const OCIO::ConstTransformRcPtr& transform) {
  if (const auto file = OCIO::DynamicPtrCast<const OCIO::FileTransform>(transform)) {
    OCIO::TransformRcPtr lut = shippedLut(file->getSrc())->createEditableCopy();
    auto* lut3d = static_cast<OCIO::Lut3DTransform*>(lut.get());
    lut3d->setInterpolation(file->getInterpolation());
    lut3d->setDirection(file->getDirection());
    return lut;
  }
  if (const auto group = OCIO::DynamicPtrCast<const OCIO::GroupTransform>(transform)) {
    OCIO::GroupTransformRcPtr copy = OCIO::GroupTransform::Create();
    copy->setDirection(group->getDirection());
    for (int i = 0; i < group->getNumTransforms(); ++i) {
      copy->appendTransform(withShippedLuts(group->getTransform(i))->createEditableCopy());
    }
    return copy;
  }
  return transform;
}

}  // namespace crossray
