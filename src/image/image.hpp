#pragma once
// The float image both pipelines render into and `crossray diff` reads back: a set of named
// channels of one width and height, grouped by name into layers the way OpenEXR groups them
// ("N.X" is channel X of layer N). Row 0 is the top row (as in files), x runs to the right.
//
// A render has an RGBA beauty layer plus optional AOV layers, with these channel names (the
// conventions oiiotool, exrheader and Nuke read as layers):
//   beauty  R G B A               linear Rec.709 radiance, alpha-premultiplied (EXR rule);
//                                 A = 1 where a primary ray hit, 0 where it escaped
//   depth   Z                     the primary ray's parameter t at the hit with the ray
//                                 direction normalized, i.e. the distance from the eye (an
//                                 orthographic camera: from the image plane) in world
//                                 units; not camera-space z, not NDC depth; +infinity
//                                 where nothing was hit (toImage can put a finite value
//                                 there instead, for filters that multiply: inf x 0 = NaN)
//   normal  N.X N.Y N.Z           world-space unit shading normal, 0 0 0 where nothing was hit
//   albedo  albedo.R albedo.G albedo.B   diffuse reflectance, linear Rec.709, 0 on a miss
//   objectId  id                  the hit object's index as an integer-valued float, 0 for
//                                 a miss (objects count from 1). Float, not uint32: Nuke
//                                 turns every channel into float anyway, oiiotool does its
//                                 arithmetic in float, and a float holds every integer up
//                                 to 2^24 exactly, far more objects than a scene has. "id"
//                                 is OpenEXR's standard name for "a numerical identifier
//                                 for the object represented by a sample".
#include <array>
#include <cstdint>
#include <limits>
#include <span>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include "frame/frame.hpp"
#include "math/types.hpp"

namespace crossray {

// Header attributes crossray writes are strings, ints or floats. Attributes of other types
// read from a file (matrices, vectors, timecodes...) arrive as their text form.
using AttributeValue = std::variant<std::string, int, float>;

struct Attribute {
  std::string name;
  AttributeValue value;
};

// A 4x4 matrix as OpenEXR's M44f (Imath) holds it: the row-vector convention, p' = p M, with
// element [row][column] at index 4 row + column, so the translation is elements 12..14.
// Written as a "m44f" attribute under its own name (OpenEXR's standard attributes such as
// worldToCamera and worldToNDC, ImfStandardAttributes.h).
struct MatrixAttribute {
  std::string name;
  std::array<float, 16> value;
};

enum class Aov { Depth, Normal, Albedo, ObjectId };

// The channel names of a layer, in the order crossray writes them.
std::span<const std::string_view> beautyChannelNames();
std::span<const std::string_view> aovChannelNames(Aov aov);
std::string_view aovName(Aov aov);  // "depth", "normal", "albedo", "objectId"

// Object ids must stay below 2^24 to be exact in a float channel.
inline constexpr std::uint32_t kMaxObjectId = (1u << 24) - 1;
// Neither side may exceed this (it keeps width * height * channels far from overflow).
inline constexpr int kMaxImageDimension = 65536;

struct ImageChannel {
  std::string name;           // the file's channel name, e.g. "R", "Z", "N.X"
  std::vector<float> values;  // width * height values, row 0 first (the top row)
};

class Image {
 public:
  Image() = default;  // 0 x 0, no channels
  // A render target: an RGBA beauty layer of zeros. Throws InputError unless both sides
  // are in [1, kMaxImageDimension].
  Image(int width, int height);
  // An image without channels (for readers and tests that build their own channel set).
  static Image withoutChannels(int width, int height);

  int width() const { return width_; }
  int height() const { return height_; }

  // Where these pixels lie in the full frame, as an EXR data window inside its display
  // window: a crop render holds a window of the full image. By default the image is the
  // whole frame (origin 0, 0, full size = width x height). Throws InputError unless the
  // full size is in [1, kMaxImageDimension] and the origin within +-kMaxImageDimension.
  void setFrame(int originX, int originY, int fullWidth, int fullHeight);
  int originX() const { return originX_; }
  int originY() const { return originY_; }
  int fullWidth() const { return fullWidth_ > 0 ? fullWidth_ : width_; }
  int fullHeight() const { return fullHeight_ > 0 ? fullHeight_ : height_; }
  const std::vector<ImageChannel>& channels() const { return channels_; }

  // Adds a channel filled with `initial`. Throws InputError for an empty or duplicate name.
  ImageChannel& addChannel(std::string name, float initial = 0.0f);
  const ImageChannel* findChannel(std::string_view name) const;
  ImageChannel* findChannel(std::string_view name);

  // Adds an AOV layer (no-op if it is already there) filled with its miss value.
  void addAov(Aov aov);
  bool hasAov(Aov aov) const;
  bool hasBeauty() const;

  // Per-pixel access for the pipelines. The layer must exist (checked only by assert: these
  // are hot-loop calls), x in [0, width), y in [0, height) with y = 0 the top row.
  void setBeauty(int x, int y, const Vec4f& rgba);
  Vec4f beauty(int x, int y) const;
  void setDepth(int x, int y, float t);
  float depth(int x, int y) const;
  void setNormal(int x, int y, const Vec3f& n);
  Vec3f normal(int x, int y) const;
  void setAlbedo(int x, int y, const Vec3f& albedo);
  Vec3f albedo(int x, int y) const;
  // Throws InputError for an id above kMaxObjectId (it would not survive as a float).
  void setObjectId(int x, int y, std::uint32_t id);
  std::uint32_t objectId(int x, int y) const;

  // Header attributes of an image read from a file, in the file's order (writers take
  // their metadata separately, see image_io.hpp).
  std::vector<Attribute> attributes;
  const Attribute* findAttribute(std::string_view name) const;
  // Read from an OpenEXR file (empty for other formats): each channel's stored type, "half",
  // "float" or "uint", in channels()' order, and the M44f attributes exactly (`attributes`
  // holds them as text).
  std::vector<std::string> storedTypes;
  std::vector<MatrixAttribute> matrices;

 private:
  // Channel indices of the beauty layer (0) and the AOV layers (1 + Aov), -1 if absent.
  static constexpr int kLayers = 5;
  void indexLayers();
  std::size_t pixel(int x, int y) const;
  float& value(int layer, int component, int x, int y);
  float value(int layer, int component, int x, int y) const;

  int width_ = 0;
  int height_ = 0;
  int originX_ = 0;
  int originY_ = 0;
  int fullWidth_ = 0;  // 0: the image's own size
  int fullHeight_ = 0;
  std::vector<ImageChannel> channels_;
  int layerChannels_[kLayers][4] = {
      {-1, -1, -1, -1}, {-1, -1, -1, -1}, {-1, -1, -1, -1}, {-1, -1, -1, -1}, {-1, -1, -1, -1}};
};

// A rendered frame as an image: the beauty layer, then the `aovs` layers in that order, in
// the frame's place in the full image; Z is `depthMiss` where nothing was hit (the frame's
// +infinity). Throws InputError for an object id above kMaxObjectId.
Image toImage(const Frame& frame, const std::vector<Aov>& aovs,
              float depthMiss = std::numeric_limits<float>::infinity());

}  // namespace crossray
