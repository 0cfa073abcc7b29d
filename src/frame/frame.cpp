#include "frame/frame.hpp"

#include <limits>

namespace crossray {

Frame::Frame(int width, int height, PixelWindow w)
    : window(w), fullWidth(width), fullHeight(height) {
  const std::size_t n = std::size_t(w.width()) * std::size_t(w.height());
  rgba.assign(n, Vec4f(0.0f));
  depth.assign(n, std::numeric_limits<float>::infinity());
  normal.assign(n, Vec3f(0.0f));
  albedo.assign(n, Vec3f(0.0f));
  objectId.assign(n, 0);
}

}  // namespace crossray
