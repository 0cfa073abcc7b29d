#include "texture/texture.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string>

#include "math/errors.hpp"
#include "math/memory_budget.hpp"

namespace crossray {
namespace {

// One tap of the per-axis box filter that makes a child level.
struct Tap {
  int index;
  double weight;
};

// The parent texels child texel `i` averages along one axis (see MipChain::build). An odd
// parent of 2n + 1 texels and a child of n: weights (n - i, n, i + 1) / (2n + 1), which sum to
// 1, and each parent texel receives n / (2n + 1) in total (texel 2i from child i and, as its
// third tap, from child i - 1), so the filter is an exact box of width (2n + 1) / n.
int childTaps(int parentSize, int i, Tap taps[3]) {
  if (parentSize == 1) {
    taps[0] = {0, 1.0};
    return 1;
  }
  if (parentSize % 2 == 0) {
    taps[0] = {2 * i, 0.5};
    taps[1] = {2 * i + 1, 0.5};
    return 2;
  }
  const int n = parentSize / 2;
  const double size = parentSize;
  taps[0] = {2 * i, (n - i) / size};
  taps[1] = {2 * i + 1, n / size};
  taps[2] = {2 * i + 2, (i + 1) / size};
  return 3;
}

// GL 4.5 §8.14.2, Table 8.20, for integer texel indices; fmod is the floored modulus there.
int wrapIndex(std::int64_t i, int size, TextureWrap wrap) {
  const std::int64_t n = size;
  switch (wrap) {
    case TextureWrap::Repeat: {
      const std::int64_t m = i % n;
      return static_cast<int>(m < 0 ? m + n : m);
    }
    case TextureWrap::ClampToEdge: return static_cast<int>(std::clamp<std::int64_t>(i, 0, n - 1));
    case TextureWrap::MirroredRepeat: {
      std::int64_t m = i % (2 * n);
      if (m < 0) m += 2 * n;
      const std::int64_t a = m - n;
      const std::int64_t mirrored = a >= 0 ? a : -(1 + a);
      return static_cast<int>((n - 1) - mirrored);
    }
  }
  return 0;
}

// u = size * s - 1/2 in texel units, made safe to convert to an integer: a NaN or infinite
// coordinate samples as s = 0, and a huge one is first reduced by whole periods of its wrap
// mode (the clamped modes saturate), which leaves the texels and weights GL's rule selects.
double texelCoordinate(double s, int size, TextureWrap wrap) {
  if (!std::isfinite(s)) s = 0.0;
  double u = size * s - 0.5;
  constexpr double kLarge = 1 << 30;
  if (std::abs(u) > kLarge) {
    if (wrap == TextureWrap::ClampToEdge) return std::clamp(u, -1.0, static_cast<double>(size));
    const double period = wrap == TextureWrap::Repeat ? size : 2.0 * size;
    u -= period * std::floor(u / period);
  }
  return u;
}

Vec4 load(const std::vector<float>& rgba, int width, int i, int j) {
  const std::size_t k = (static_cast<std::size_t>(j) * static_cast<std::size_t>(width) +
                         static_cast<std::size_t>(i)) *
                        4;
  return Vec4(rgba[k], rgba[k + 1], rgba[k + 2], rgba[k + 3]);
}

const char* faceName(int face) {
  static const char* const kNames[6] = {"+x", "-x", "+y", "-y", "+z", "-z"};
  return kNames[face];
}

}  // namespace

MipChain MipChain::build(int width, int height, std::vector<float> rgba) {
  if (width < 1 || height < 1) {
    throw InputError("texture size " + std::to_string(width) + " x " + std::to_string(height) +
                     " must be at least 1 x 1");
  }
  const std::uint64_t expected =
      static_cast<std::uint64_t>(width) * static_cast<std::uint64_t>(height) * 4u;
  if (rgba.size() != expected) {
    throw InputError("texture of " + std::to_string(width) + " x " + std::to_string(height) +
                     " needs " + std::to_string(expected) + " floats, got " +
                     std::to_string(rgba.size()));
  }
  MipChain chain;
  chain.levels_.push_back({width, height, std::move(rgba)});
  while (chain.levels_.back().width > 1 || chain.levels_.back().height > 1) {
    const Level& parent = chain.levels_.back();
    Level child;
    child.width = std::max(1, parent.width / 2);
    child.height = std::max(1, parent.height / 2);
    child.rgba.resize(static_cast<std::size_t>(child.width) *
                      static_cast<std::size_t>(child.height) * 4);
    for (int j = 0; j < child.height; ++j) {
      Tap ty[3];
      const int ny = childTaps(parent.height, j, ty);
      for (int i = 0; i < child.width; ++i) {
        Tap tx[3];
        const int nx = childTaps(parent.width, i, tx);
        Vec4 sum(0.0);
        for (int b = 0; b < ny; ++b) {
          for (int a = 0; a < nx; ++a) {
            sum += (tx[a].weight * ty[b].weight) *
                   load(parent.rgba, parent.width, tx[a].index, ty[b].index);
          }
        }
        const std::size_t k = (static_cast<std::size_t>(j) * static_cast<std::size_t>(child.width) +
                               static_cast<std::size_t>(i)) *
                              4;
        for (int c = 0; c < 4; ++c) {
          child.rgba[k + static_cast<std::size_t>(c)] = static_cast<float>(sum[c]);
        }
      }
    }
    chain.levels_.push_back(std::move(child));
  }
  return chain;
}

Vec4 MipChain::texel(int level, int i, int j, TextureWrap wrapS, TextureWrap wrapT) const {
  const Level& l = levels_.at(static_cast<std::size_t>(level));
  return load(l.rgba, l.width, wrapIndex(i, l.width, wrapS), wrapIndex(j, l.height, wrapT));
}

Vec4 MipChain::bilinear(int level, Vec2 st, TextureWrap wrapS, TextureWrap wrapT) const {
  const Level& l = levels_.at(static_cast<std::size_t>(level));
  // (7.17): i = floor(w s - 1/2), alpha = frac(w s - 1/2); likewise j, beta.
  const double u = texelCoordinate(st.x, l.width, wrapS);
  const double v = texelCoordinate(st.y, l.height, wrapT);
  const double fu = std::floor(u);
  const double fv = std::floor(v);
  const double alpha = u - fu;
  const double beta = v - fv;
  const auto i = static_cast<std::int64_t>(fu);
  const auto j = static_cast<std::int64_t>(fv);
  const int i0 = wrapIndex(i, l.width, wrapS);
  const int i1 = wrapIndex(i + 1, l.width, wrapS);
  const int j0 = wrapIndex(j, l.height, wrapT);
  const int j1 = wrapIndex(j + 1, l.height, wrapT);
  // (7.18)
  return (1.0 - alpha) * (1.0 - beta) * load(l.rgba, l.width, i0, j0) +
         alpha * (1.0 - beta) * load(l.rgba, l.width, i1, j0) +
         (1.0 - alpha) * beta * load(l.rgba, l.width, i0, j1) +
         alpha * beta * load(l.rgba, l.width, i1, j1);
}

Vec4 MipChain::trilinear(Vec2 st, double lambda, TextureWrap wrapS, TextureWrap wrapT) const {
  // lambda <= 0: GL magnification (LINEAR on the base level); NaN takes this branch too.
  if (!(lambda > 0.0)) return bilinear(0, st, wrapS, wrapT);
  const int last = levelCount() - 1;
  lambda = std::min(lambda, static_cast<double>(last));
  const int d1 = static_cast<int>(std::floor(lambda));
  const int d2 = std::min(d1 + 1, last);  // the book (§7.5.4) leaves this clamp unstated
  const double f = lambda - d1;
  const Vec4 t1 = bilinear(d1, st, wrapS, wrapT);
  if (f == 0.0 || d2 == d1) return t1;
  // (7.21)
  return (1.0 - f) * t1 + f * bilinear(d2, st, wrapS, wrapT);
}

double lodFromDerivatives(Vec2 dstdx, Vec2 dstdy, int width, int height) {
  // (7.20) with u = w s, v = h t.
  const double ux = width * dstdx.x;
  const double vx = height * dstdx.y;
  const double uy = width * dstdy.x;
  const double vy = height * dstdy.y;
  const double rhoX = std::sqrt(ux * ux + vx * vx);
  const double rhoY = std::sqrt(uy * uy + vy * vy);
  return std::log2(std::max(rhoX, rhoY));  // log2(0) = -infinity
}

CubeMap::CubeMap(std::array<MipChain, 6> faces) : faces_(std::move(faces)) {
  const int size = faces_[0].levelCount() > 0 ? faces_[0].width(0) : 0;
  for (int f = 0; f < 6; ++f) {
    const MipChain& face = faces_[static_cast<std::size_t>(f)];
    if (face.levelCount() == 0) {
      throw InputError(std::string("cube map ") + faceName(f) + " face is empty");
    }
    if (face.width(0) != face.height(0)) {
      throw InputError(std::string("cube map ") + faceName(f) + " face is " +
                       std::to_string(face.width(0)) + " x " + std::to_string(face.height(0)) +
                       "; faces must be square");
    }
    if (face.width(0) != size) {
      throw InputError(std::string("cube map ") + faceName(f) + " face is " +
                       std::to_string(face.width(0)) + " x " + std::to_string(face.height(0)) +
                       " but the +x face is " + std::to_string(size) + " x " +
                       std::to_string(size) + "; all faces must be the same size");
    }
  }
}

CubeFaceCoords CubeMap::faceCoords(Vec3 dir) {
  const double x = dir.x;
  const double y = dir.y;
  const double z = dir.z;
  const double ax = std::abs(x);
  const double ay = std::abs(y);
  const double az = std::abs(z);
  if (!std::isfinite(ax) || !std::isfinite(ay) || !std::isfinite(az) ||
      std::max({ax, ay, az}) == 0.0) {
    return {0, Vec2(0.5)};
  }
  const int face =
      ax >= ay && ax >= az ? (x > 0.0 ? 0 : 1) : (ay >= az ? (y > 0.0 ? 2 : 3) : (z > 0.0 ? 4 : 5));
  return {face, faceCoordsOn(face, dir)};
}

Vec2 CubeMap::faceCoordsOn(int face, Vec3 dir) {
  const double x = dir.x;
  const double y = dir.y;
  const double z = dir.z;
  // Table 7.1 (§7.5.3); each division is by the signed major component.
  switch (face) {
    case 0: return Vec2(0.5 - z / (2.0 * x), 0.5 - y / (2.0 * x));
    case 1: return Vec2(0.5 - z / (2.0 * x), 0.5 + y / (2.0 * x));
    case 2: return Vec2(0.5 + x / (2.0 * y), 0.5 + z / (2.0 * y));
    case 3: return Vec2(0.5 - x / (2.0 * y), 0.5 + z / (2.0 * y));
    case 4: return Vec2(0.5 + x / (2.0 * z), 0.5 - y / (2.0 * z));
    case 5: return Vec2(0.5 + x / (2.0 * z), 0.5 + y / (2.0 * z));
    default: break;
  }
  throw InputError("cube map face index " + std::to_string(face) + " is not in [0, 5]");
}

Vec3 CubeMap::direction(int face, Vec2 st) {
  const double a = 2.0 * st.x - 1.0;
  const double b = 2.0 * st.y - 1.0;
  switch (face) {
    case 0: return Vec3(1.0, -b, -a);
    case 1: return Vec3(-1.0, -b, a);
    case 2: return Vec3(a, 1.0, b);
    case 3: return Vec3(a, -1.0, -b);
    case 4: return Vec3(a, -b, 1.0);
    case 5: return Vec3(-a, -b, -1.0);
    default: break;
  }
  throw InputError("cube map face index " + std::to_string(face) + " is not in [0, 5]");
}

Vec4 CubeMap::sample(Vec3 dir, double lambda) const {
  const CubeFaceCoords c = faceCoords(dir);
  return faces_[static_cast<std::size_t>(c.face)].trilinear(c.st, lambda, TextureWrap::ClampToEdge,
                                                            TextureWrap::ClampToEdge);
}

Vec2 CubeMap::equirectCoords(Vec3 dir) {
  const double length = glm::length(dir);
  if (!(length > 0.0) || !std::isfinite(length)) return Vec2(0.5);
  const Vec3 d = dir / length;
  // + 0.0 turns -0 into +0, so the poles (x = z = 0) land on u = 1/2 whatever the zeros' signs.
  const double u = 0.5 + std::atan2(d.x + 0.0, -d.z + 0.0) / (2.0 * kPi);
  const double v = std::acos(std::clamp(d.y, -1.0, 1.0)) / kPi;
  return Vec2(u, v);
}

CubeMap CubeMap::fromEquirect(const MipChain& image) {
  return fromEquirect(image, std::max(1, std::min(image.width(0) / 4, image.height(0) / 2)));
}

CubeMap CubeMap::fromEquirect(const MipChain& image, int faceSize) {
  if (faceSize < 1) {
    throw InputError("cube map face size " + std::to_string(faceSize) + " must be at least 1");
  }
  // Six faces of float RGBA texels and their MIP levels (4/3 of the top level).
  checkMemoryBudget(6.0 * 16.0 * double(faceSize) * double(faceSize) * 4.0 / 3.0,
                    "an environment cube map of " + std::to_string(faceSize) + " x " +
                        std::to_string(faceSize) + " texels a face");
  std::array<MipChain, 6> faces;
  const std::size_t n = static_cast<std::size_t>(faceSize);
  for (int f = 0; f < 6; ++f) {
    std::vector<float> rgba(n * n * 4);
    for (int j = 0; j < faceSize; ++j) {
      for (int i = 0; i < faceSize; ++i) {
        const Vec2 centre((i + 0.5) / faceSize, (j + 0.5) / faceSize);
        const Vec4 c = image.bilinear(0, equirectCoords(direction(f, centre)), TextureWrap::Repeat,
                                      TextureWrap::ClampToEdge);
        const std::size_t k = (static_cast<std::size_t>(j) * n + static_cast<std::size_t>(i)) * 4;
        for (int ch = 0; ch < 4; ++ch) {
          rgba[k + static_cast<std::size_t>(ch)] = static_cast<float>(c[ch]);
        }
      }
    }
    faces[static_cast<std::size_t>(f)] = MipChain::build(faceSize, faceSize, std::move(rgba));
  }
  return CubeMap(std::move(faces));
}

}  // namespace crossray
