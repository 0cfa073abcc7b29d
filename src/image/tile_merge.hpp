#pragma once
// Assembling crop renders into the full frame (`crossray merge`, docs/farm.md "Merging
// tiles"). A tile is an EXR file `crossray trace --crop` wrote: its data window is the crop,
// inside a display window of the full frame, and its header records how it was rendered. The
// merged frame holds every tile's pixels where the tile lies, every channel with the tiles'
// names, order and stored types (half or float), the tiles' compression, and their header.
// Four attributes are each tile's own; the merge sets them:
//   crossray:commandLine        the merge's own command line
//   crossray:renderTime         the sum of the tiles' (seconds spent rendering, all tiles)
//   crossray:nonFiniteSamples   the sum of the tiles' (what a full render counts)
//   DateTime                    the latest of the tiles' (when the last pixel was written)
// so a full render of the same scene with the same settings and build has the same pixels
// and the same attributes but commandLine, renderTime and DateTime, and merging the same
// tiles with the same command line writes the same bytes.
//
// The Cryptomatte header (cryptomatte/<key>/*, image/cryptomatte.hpp) is kept with the
// crossray:* attributes; its channels are merged as every other channel is.
//
// Every other attribute must be equal in every tile (scene and input digests, seed, samples,
// resolution, build, pipeline, camera, Embree ISA, libm...), and so must the display window,
// the channel list and types and the compression; tiles must not overlap and must cover the
// frame. Anything else is refused with an InputError naming the files and the values.
#include <cstdint>
#include <string>
#include <vector>

#include "image/exr_file.hpp"
#include "image/image.hpp"

namespace crossray {

// A merged frame, ready for encodeExr.
struct MergedExr {
  Image image;  // the full frame, origin 0, 0
  ExrCompression compression = ExrCompression::Zip;
  std::vector<std::string> halfChannels;
  std::vector<Attribute> attributes;  // Software, DateTime, crossray:* and cryptomatte/*
  std::vector<MatrixAttribute> matrices;
  std::size_t tiles = 0;
};

// Tiles are added one at a time (each may be freed once added): the frame is allocated at the
// first, which fixes what every later one must match.
class TileMerge {
 public:
  // `maxValues` bounds the full frame's width x height x channels, as readImage's budget
  // bounds one file.
  explicit TileMerge(std::uint64_t maxValues);

  // Checks `tile` (an image read from `path` by readImage) against the first tile and the
  // tiles before it, and copies its pixels into the frame. Throws InputError naming `path`
  // (and the tile it conflicts with) for a file that is not a crossray EXR render, an
  // attribute, channel or window that differs from the first tile's, a window outside the
  // display window, an overlap with an earlier tile, or a NaN value.
  void add(const std::string& path, const Image& tile);

  // The merged frame, its header as above. Throws InputError when no tile was added or when
  // the tiles leave pixels uncovered, listing each missing rectangle as x0,y0,x1,y1 (x1, y1
  // exclusive, the form of trace --crop).
  // The frame moves into the result: finish once.
  MergedExr finish(const std::string& commandLine);

 private:
  struct Placed {
    std::string path;
    int x0, y0, x1, y1;
    float renderSeconds;
  };
  void start(const std::string& path, const Image& tile);
  void checkHeader(const std::string& path, const Image& tile) const;

  std::uint64_t maxValues_;
  std::string firstPath_;
  Image frame_;
  std::vector<std::string> storedTypes_;
  std::vector<Attribute> shared_;  // the attributes every tile must have, with their values
  std::vector<MatrixAttribute> matrices_;
  ExrCompression compression_ = ExrCompression::Zip;
  std::vector<Placed> placed_;
  std::vector<std::uint8_t> covered_;  // per pixel of the frame
  bool hasRenderTime_ = false;
  std::uint64_t nonFiniteSamples_ = 0;
  bool hasNonFiniteSamples_ = false;
  bool hasDateTime_ = false;
  std::string latestDateTime_;
};

// Reads each file with readImage (one at a time) into a TileMerge and finishes it. Throws
// InputError as TileMerge does, and for a file that cannot be read.
MergedExr mergeTiles(const std::vector<std::string>& paths, const std::string& commandLine);

// The merged frame's EXR file (encodeExr with its compression, half channels and header).
std::vector<unsigned char> encodeMergedExr(const MergedExr& merged);

}  // namespace crossray
