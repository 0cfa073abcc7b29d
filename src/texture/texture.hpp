#pragma once
// Texels and the filters both pipelines share (§7.5; docs/textures.md).
//
// The ray tracer samples these levels with the functions below and the raster path uploads
// exactly the same levels (glTexImage2D per level, GL_RGBA32F, rows in file order), so the two
// agree: level k is max(1, floor(w / 2^k)) x max(1, floor(h / 2^k)), GL's own size rule, and the
// filters follow the GL 4.5 specification where the book leaves a choice open (§7.5.4).
//
// Texture space (7.17): texel (i, j) of a w x h level is centred at ((i + 1/2) / w,
// (j + 1/2) / h), and row j = 0 is the first row of the file (GL's t = 0).
#include <array>
#include <cstddef>
#include <vector>

#include "math/types.hpp"
#include "texture/texture_desc.hpp"

namespace crossray {

// One 2D texture with all its MIP levels down to 1 x 1. Texels are RGBA float, interleaved,
// row-major, row 0 first: what the GL path uploads.
class MipChain {
 public:
  // Level 0 is `rgba` (width * height * 4 floats). Each further level is built from the one
  // above by an exact box filter (docs/textures.md): per axis, an even parent averages pairs
  // (weights 1/2, 1/2); an odd parent of size 2n + 1 gives child i the three taps 2i, 2i + 1,
  // 2i + 2 with weights (n - i, n, i + 1) / (2n + 1), so every parent texel contributes the same
  // total weight and none is dropped; a parent of size 1 is copied. Throws InputError for a
  // non-positive size or a texel count that is not width * height * 4.
  static MipChain build(int width, int height, std::vector<float> rgba);

  int levelCount() const { return static_cast<int>(levels_.size()); }
  int width(int level) const { return levels_.at(static_cast<std::size_t>(level)).width; }
  int height(int level) const { return levels_.at(static_cast<std::size_t>(level)).height; }
  const std::vector<float>& texels(int level) const {
    return levels_.at(static_cast<std::size_t>(level)).rgba;
  }

  // Texel (i, j) of `level` after GL's wrap rule for integer texel indices (GL 4.5 §8.14.2,
  // Table 8.20): Repeat i mod w; ClampToEdge clamp(i, 0, w - 1); MirroredRepeat
  // (w - 1) - mirror((i mod 2w) - w) with mirror(a) = a for a >= 0, -(1 + a) otherwise.
  Vec4 texel(int level, int i, int j, TextureWrap wrapS, TextureWrap wrapT) const;

  // Bilinear filtering (7.17, 7.18): i = floor(w s - 1/2), alpha = frac(w s - 1/2), and
  // likewise j, beta for t; the wrap rule applies to i, i + 1, j and j + 1 separately, as GL
  // does. `level` must be in [0, levelCount()).
  Vec4 bilinear(int level, Vec2 st, TextureWrap wrapS, TextureWrap wrapT) const;

  // Trilinear filtering (7.21) as GL's LINEAR_MIPMAP_LINEAR with LINEAR magnification:
  // lambda <= 0 (or NaN) is magnification, level 0 bilinear; otherwise lambda is clamped to
  // [0, levelCount() - 1] and levels floor(lambda) and floor(lambda) + 1 (the latter clamped to
  // the last level) are blended by frac(lambda).
  Vec4 trilinear(Vec2 st, double lambda, TextureWrap wrapS, TextureWrap wrapT) const;

 private:
  struct Level {
    int width = 0;
    int height = 0;
    std::vector<float> rgba;
  };
  std::vector<Level> levels_;
};

// The level of detail (7.20): rho = max(|(w ds/dx, h dt/dx)|, |(w ds/dy, h dt/dy)|),
// lambda = log2 rho, for the level-0 size w x h. rho = 0 gives -infinity (magnification).
double lodFromDerivatives(Vec2 dstdx, Vec2 dstdy, int width, int height);

// Which cube face a direction selects and where on it (Table 7.1, §7.5.3).
struct CubeFaceCoords {
  int face = 0;  // GL order: 0 +x, 1 -x, 2 +y, 3 -y, 4 +z, 5 -z
  Vec2 st{0.5};  // (s', t') in [0, 1] on that face, t' = 0 the face image's first row
};

// Six square MIP chains of one size, in GL order +x -x +y -y +z -z.
class CubeMap {
 public:
  // Throws InputError unless every face is square and all six have the same size.
  explicit CubeMap(std::array<MipChain, 6> faces);

  const std::array<MipChain, 6>& faces() const { return faces_; }
  const MipChain& face(int index) const { return faces_.at(static_cast<std::size_t>(index)); }
  int size() const { return faces_[0].width(0); }

  // Table 7.1 exactly as the book prints it (the GL specification's sc, tc, ma table): the face is
  // the component of largest magnitude and its sign, and s', t' are divided by that signed
  // component. Ties between equal magnitudes prefer x, then y, then z (the order Mesa's swrast
  // and softpipe samplers test in).
  // A zero direction or one with a NaN or infinite component gives face 0 (+x) at (0.5, 0.5).
  static CubeFaceCoords faceCoords(Vec3 dir);
  // Table 7.1's (s', t') of `face` for any direction, as if that face were selected (the
  // derivatives of a face's coordinates across pixels whose directions leave it, 7.20).
  // Throws InputError for a face outside [0, 5].
  static Vec2 faceCoordsOn(int face, Vec3 dir);

  // The direction whose faceCoords are (face, st): the inverse of Table 7.1, not normalized
  // (its major component is +-1).
  static Vec3 direction(int face, Vec2 st);

  // Trilinear on the selected face with ClampToEdge in s and t (the GL path must leave
  // GL_TEXTURE_CUBE_MAP_SEAMLESS disabled to match); lambda as in MipChain::trilinear, for the
  // face's level-0 size.
  Vec4 sample(Vec3 dir, double lambda) const;

  // A cube map from an equirectangular (latitude-longitude) image in a y-up world: direction
  // (x, y, z) sits at u = 1/2 + atan2(x, -z) / (2 pi) (atan2, not the arccos form of C.14), v =
  // acos(y) / pi, with v = 0 the image's first (top) row; so -z is the image's centre and +y
  // its top row. Each face texel is the image's level 0 sampled bilinearly (Repeat in u,
  // ClampToEdge in v) at the direction of the texel's centre. faceSize defaults to
  // min(width / 4, height / 2) (at least 1), the image's resolution at the centre of the four
  // side faces in both directions (a 2:1 image's width / 4; a thin strip gives small faces).
  // Throws InputError for faceSize < 1.
  static CubeMap fromEquirect(const MipChain& image);
  static CubeMap fromEquirect(const MipChain& image, int faceSize);

  // The equirectangular (u, v) of a direction (need not be unit length; zero gives (0.5, 0.5)).
  static Vec2 equirectCoords(Vec3 dir);

 private:
  std::array<MipChain, 6> faces_;
};

}  // namespace crossray
