#pragma once
// Display images (PNG, JPEG) through OpenColorIO: the beauty's scene-linear Rec.709 values
// go through a display/view transform and are quantized to 8 bits. The config is $OCIO when
// that is set, otherwise the one the project ships (ocio/config.ocio, compiled into the
// library so an installed binary needs no file beside it): display "sRGB" with the views
// "Standard" (the IEC 61966-2-1 sRGB curve) and "Raw" (values unchanged). OCIO itself is
// called in the run-time module (display_module.hpp); every function below but
// ocioConfigSource loads it, and throws RenderError if it cannot.
#include <cstdint>
#include <string>
#include <vector>

#include "image/image.hpp"

namespace crossray {

struct DisplayView {
  std::string display;
  std::string view;
};

// Where the config comes from: "$OCIO=<path>" or "built-in ocio/config.ocio".
std::string ocioConfigSource();
std::vector<std::string> ocioDisplays();
std::vector<std::string> ocioViews(const std::string& display);

// Fills empty names with the config's defaults (the default display, its default view).
// Throws InputError listing the valid names for an unknown display or view, and for a
// config ($OCIO) that cannot be loaded.
DisplayView resolveDisplayView(const std::string& display, const std::string& view);

// The OCIO colour space a view encodes to ("sRGB" for Standard), for the file's metadata.
std::string displayColorSpace(const DisplayView& displayView);

// 8-bit display pixels of the beauty layer, interleaved, row 0 on top. With alpha (4
// channels): colour is un-premultiplied before the transform, as PNG stores unassociated
// alpha, and alpha is quantized linearly. Without (3 channels, for JPEG): the premultiplied
// colour, i.e. the image composited over black. `exposure` (EV) scales the colour by
// 2^exposure, a float multiply just before the transform (exact for whole EV: 2^1 doubles it),
// alpha unchanged. Quantization: clamp to [0, 1] (NaN -> 0), then round(255 v) with halves
// rounding up. Throws InputError if the image has no beauty or the exposure is not finite.
std::vector<std::uint8_t> toDisplay8(const Image& image, const DisplayView& displayView,
                                     bool withAlpha, float exposure = 0.0f);

}  // namespace crossray
