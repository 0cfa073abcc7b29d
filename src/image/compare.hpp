#pragma once
// Image comparison for `crossray diff` (docs/comparison.md): per-channel and overall error
// metrics, fail/warn thresholds named as OpenImageIO idiff's (with a verdict of crossray's own),
// NaN/Inf detection, the absolute difference image and a heat map; and idiff 2.4's own verdict
// reproduced exactly (compareImagesIdiff). Works on any Image readImage returns.
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "image/image.hpp"

namespace crossray {

struct CompareOptions {
  // Channel names ("R", "N.X") or layer names ("N" = every "N.*" channel), in A's order;
  // empty = every channel of A. Each must be in both images.
  std::vector<std::string> channels;
  // A channel value fails when |a - b| > fail AND |a - b| > failRelative * max(|a|, |b|)
  // (with failRelative 0 only the absolute threshold counts; idiff divides by the mean of |a|
  // and |b| instead); a pixel fails when any compared channel does. The same for warn.
  double fail = 1e-6;
  double failRelative = 0.0;
  double warn = 1e-6;
  double warnRelative = 0.0;
  double failPercent = 0.0;         // fail when more than this % of the pixels fail ...
  std::uint64_t allowFailures = 0;  // ... and more than this many pixels
  double warnPercent = 0.0;
  double hardFail = std::numeric_limits<double>::infinity();  // fail if any |a - b| exceeds it
  double hardWarn = std::numeric_limits<double>::infinity();
};

// PSNR takes the peak as 1.0 (linear HDR has no natural maximum; 1.0 is display white):
// PSNR = 10 log10(1 / MSE) = -20 log10(RMS), +infinity for identical images.
struct ErrorStats {
  std::string channel;       // the channel's name; "overall" for all compared channels together
  std::uint64_t values = 0;  // finite value pairs the statistics cover
  double meanAbs = 0.0;
  double rms = 0.0;
  double maxAbs = 0.0;
  int maxX = 0, maxY = 0;  // pixel of maxAbs (the first in row order on ties)
  std::string maxChannel;  // channel of maxAbs
  double psnr = std::numeric_limits<double>::infinity();
};

struct NonFinite {
  std::uint64_t count = 0;  // NaN or Inf values
  int x = -1, y = -1;       // the first one in row order (then channel order)
  std::string channel;
};

enum class CompareStatus { Pass = 0, Warning = 1, Failure = 2, Mismatch = 3 };

struct CompareResult {
  CompareStatus status = CompareStatus::Pass;
  std::string mismatch;               // why, for CompareStatus::Mismatch (no statistics then)
  std::vector<std::string> channels;  // the compared channels, A's order
  std::vector<std::string> notes;     // e.g. channels of B that were not compared
  std::vector<ErrorStats> perChannel;
  ErrorStats overall;
  std::uint64_t pixels = 0;
  std::uint64_t failPixels = 0, warnPixels = 0;  // pixels with a non-finite value count too
  double failPercent = 0.0, warnPercent = 0.0;
  NonFinite nonFiniteA, nonFiniteB;
};

// Compares B against A. Size or origin (data window) differences, and selected channels
// missing from either image, give CompareStatus::Mismatch. Any NaN or Inf in a compared
// channel of either image is a Failure whatever the thresholds.
CompareResult compareImages(const Image& a, const Image& b, const CompareOptions& options);

// |A - B| times `scale` for the compared channels (same names, same frame as A).
Image differenceImage(const Image& a, const Image& b, const std::vector<std::string>& channels,
                      float scale = 1.0f);

// A heat map of the per-pixel maximum |A - B| over `channels`, 0 -> black through blue,
// cyan, green, yellow to red at `scale` (the largest finite difference; 1 if that is 0);
// magenta where either value is NaN or Inf. Below the image, a legend bar with "0" and the
// scale written in a built-in 3x5 pixel font. The result's beauty layer holds the colours
// (display-ready values in [0, 1], to be written without a view transform).
// HeatMapScale::Log spreads the 6 decades below `scale` over the ramp instead (legend
// "scale*1e-6" to "scale"), so differences a linear map shows as black are visible; a
// difference under scale * 1e-6, or none, is black.
enum class HeatMapScale { Linear, Log };
inline constexpr double kLogHeatMapDecades = 6.0;
Image heatMapImage(const Image& a, const Image& b, const std::vector<std::string>& channels,
                   double scale, HeatMapScale mapping = HeatMapScale::Linear);

// OpenImageIO 2.4's idiff (ImageBufAlgo::compare and idiff's verdict), reproduced exactly
// (docs/comparison.md, "--idiff-compatible"): the union of both data windows with black outside
// either, channels by position (max of both counts, a missing channel 0), the differences in
// float, a value over a threshold when |a - b| > t and |a - b| / mean(|a|, |b|) > relative; NaN
// matches NaN and any infinity any infinity, the first other non-finite pair only sets the
// maximum to inf; a pass whenever failPixels <= allowFailures. options.channels is not used.
struct IdiffResult {
  CompareStatus status = CompareStatus::Pass;  // never Mismatch
  int width = 0, height = 0;                   // the compared window (the union)
  int channels = 0;
  std::uint64_t pixels = 0;  // A's pixel count (at least 1): the base of the percentages
  std::uint64_t failPixels = 0, warnPixels = 0;
  double meanError = 0.0, rmsError = 0.0, psnr = 0.0, maxError = 0.0;
  int maxX = 0, maxY = 0, maxChannel = 0;  // data-window coordinates, channel index
};
IdiffResult compareImagesIdiff(const Image& a, const Image& b, const CompareOptions& options);

// idiff's difference image: A - B (|A - B| with `absolute`) times `scale`, over the union of
// the data windows (0 outside either) and max(channel counts) channels by position (names from
// the image with more), in float as idiff computes it. A channel only one image has is copied
// from it (ImageBufAlgo::sub), or 0 with `absolute` (absdiff).
Image idiffDifferenceImage(const Image& a, const Image& b, bool absolute, float scale);

// The result as a JSON object (see docs/comparison.md): each number the shortest decimal
// that reads back as the same double, non-finite numbers null.
std::string compareJson(const CompareResult& result, const std::string& pathA,
                        const std::string& pathB);
// printf("%.*g", digits, value), with "inf", "-inf" and "nan" spelled out (the tables use 6
// digits).
std::string formatNumber(double value, int digits = 6);

}  // namespace crossray
