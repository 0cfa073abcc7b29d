#include "image/compare.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>

#include <nlohmann/json.hpp>

#include "math/errors.hpp"

namespace crossray {

namespace {

bool startsWith(const std::string& text, const std::string& prefix) {
  return text.size() > prefix.size() && text.compare(0, prefix.size(), prefix) == 0;
}

// Resolves --channels entries to channel names of A (exact names first, then layers).
std::vector<std::string> selectChannels(const Image& a, const std::vector<std::string>& wanted,
                                        std::string& error) {
  std::vector<std::string> names;
  auto add = [&](const std::string& n) {
    if (std::find(names.begin(), names.end(), n) == names.end()) names.push_back(n);
  };
  if (wanted.empty()) {
    for (const ImageChannel& c : a.channels()) add(c.name);
    return names;
  }
  for (const std::string& w : wanted) {
    if (a.findChannel(w)) {
      add(w);
      continue;
    }
    bool layer = false;
    for (const ImageChannel& c : a.channels()) {
      if (startsWith(c.name, w + ".")) {
        add(c.name);
        layer = true;
      }
    }
    if (!layer) {
      error = "channel or layer '" + w + "' is not in image A";
      return {};
    }
  }
  return names;
}

bool finite(float v) { return std::isfinite(v); }

// The same signed infinity in both images is agreement, not an error: crossray's Z layer
// (like most renderers') is +inf where the primary ray escaped. NaN, or an infinity in one
// image only, stays a hard failure.
bool sameInfinity(float a, float b) { return std::isinf(a) && a == b; }

// A value pair over a threshold: over both the absolute and the relative test (relative to
// max(|a|, |b|), crossray's rule; compareImagesIdiff has idiff's).
bool over(double d, double a, double b, double absolute, double relative) {
  return d > absolute && d > relative * std::max(std::fabs(a), std::fabs(b));
}

void noteNonFinite(NonFinite& nf, int x, int y, const std::string& channel) {
  if (nf.count++ == 0) {
    nf.x = x;
    nf.y = y;
    nf.channel = channel;
  }
}

struct Accumulator {
  double sumAbs = 0.0, sumSq = 0.0;
  ErrorStats stats;
  void add(double d, int x, int y, const std::string& channel) {
    ++stats.values;
    sumAbs += d;
    sumSq += d * d;
    if (stats.values == 1 || d > stats.maxAbs) {  // strict: the first maximum stays
      stats.maxAbs = d;
      stats.maxX = x;
      stats.maxY = y;
      stats.maxChannel = channel;
    }
  }
  ErrorStats finish() {
    if (stats.values > 0) {
      const double n = double(stats.values);
      stats.meanAbs = sumAbs / n;
      const double mse = sumSq / n;
      stats.rms = std::sqrt(mse);
      // Peak 1.0: PSNR = 10 log10(peak^2 / MSE).
      stats.psnr =
          mse > 0.0 ? 10.0 * std::log10(1.0 / mse) : std::numeric_limits<double>::infinity();
    }
    return stats;
  }
};

// Colour ramp black -> blue -> cyan -> green -> yellow -> red over t in [0, 1].
Vec3f ramp(double t) {
  static const std::array<Vec3f, 6> stops = {Vec3f(0, 0, 0), Vec3f(0, 0, 1), Vec3f(0, 1, 1),
                                             Vec3f(0, 1, 0), Vec3f(1, 1, 0), Vec3f(1, 0, 0)};
  t = std::clamp(t, 0.0, 1.0) * double(stops.size() - 1);
  const std::size_t i = std::min(std::size_t(t), stops.size() - 2);
  const float f = float(t - double(i));
  return stops[i] * (1.0f - f) + stops[i + 1] * f;
}

// 3x5 glyphs, one row per 3 bits (top row first, high bit on the left).
std::array<std::uint8_t, 5> glyph(char c) {
  switch (c) {
    case '0': return {7, 5, 5, 5, 7};
    case '1': return {2, 6, 2, 2, 7};
    case '2': return {7, 1, 7, 4, 7};
    case '3': return {7, 1, 7, 1, 7};
    case '4': return {5, 5, 7, 1, 1};
    case '5': return {7, 4, 7, 1, 7};
    case '6': return {7, 4, 7, 5, 7};
    case '7': return {7, 1, 1, 1, 1};
    case '8': return {7, 5, 7, 5, 7};
    case '9': return {7, 5, 7, 1, 7};
    case '.': return {0, 0, 0, 0, 2};
    case '-': return {0, 0, 7, 0, 0};
    case '+': return {0, 2, 7, 2, 0};
    case 'e': return {0, 7, 7, 4, 7};
    default: return {0, 0, 0, 0, 0};
  }
}

constexpr int kFontScale = 2;  // each font pixel drawn as 2 x 2
constexpr int kGlyphAdvance = 4 * kFontScale;

void drawText(Image& image, int x0, int y0, const std::string& text) {
  for (std::size_t k = 0; k < text.size(); ++k) {
    const auto rows = glyph(text[k]);
    for (int gy = 0; gy < 5; ++gy) {
      for (int gx = 0; gx < 3; ++gx) {
        if (!(rows[std::size_t(gy)] & (4 >> gx))) continue;
        for (int s = 0; s < kFontScale * kFontScale; ++s) {
          const int x = x0 + int(k) * kGlyphAdvance + gx * kFontScale + s % kFontScale;
          const int y = y0 + gy * kFontScale + s / kFontScale;
          if (x >= 0 && x < image.width() && y >= 0 && y < image.height()) {
            image.setBeauty(x, y, Vec4f(1, 1, 1, 1));
          }
        }
      }
    }
  }
}

}  // namespace

CompareResult compareImages(const Image& a, const Image& b, const CompareOptions& options) {
  CompareResult r;
  r.status = CompareStatus::Mismatch;
  if (a.width() != b.width() || a.height() != b.height() || a.originX() != b.originX() ||
      a.originY() != b.originY()) {
    r.mismatch = "data windows differ: A is " + std::to_string(a.width()) + "x" +
                 std::to_string(a.height()) + " at (" + std::to_string(a.originX()) + ", " +
                 std::to_string(a.originY()) + "), B is " + std::to_string(b.width()) + "x" +
                 std::to_string(b.height()) + " at (" + std::to_string(b.originX()) + ", " +
                 std::to_string(b.originY()) + ")";
    return r;
  }
  r.channels = selectChannels(a, options.channels, r.mismatch);
  if (!r.mismatch.empty()) return r;
  if (r.channels.empty()) {
    r.mismatch = "image A has no channels";
    return r;
  }
  std::vector<const ImageChannel*> ca, cb;
  for (const std::string& name : r.channels) {
    const ImageChannel* bc = b.findChannel(name);
    if (!bc) {
      r.mismatch = "channel '" + name + "' of image A is missing in image B";
      return r;
    }
    ca.push_back(a.findChannel(name));
    cb.push_back(bc);
  }
  if (options.channels.empty()) {
    for (const ImageChannel& c : b.channels()) {
      if (!a.findChannel(c.name))
        r.notes.push_back("channel '" + c.name + "' of B is not in A: not compared");
    }
  }
  r.status = CompareStatus::Pass;

  std::vector<Accumulator> acc(r.channels.size());
  Accumulator all;
  const int w = a.width(), h = a.height();
  r.pixels = std::uint64_t(w) * std::uint64_t(h);
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      const std::size_t i = std::size_t(y) * std::size_t(w) + std::size_t(x);
      bool fails = false, warns = false;
      for (std::size_t c = 0; c < r.channels.size(); ++c) {
        const float va = ca[c]->values[i], vb = cb[c]->values[i];
        if (sameInfinity(va, vb)) {
          acc[c].add(0.0, x, y, r.channels[c]);
          all.add(0.0, x, y, r.channels[c]);
          continue;
        }
        if (!finite(va)) noteNonFinite(r.nonFiniteA, x, y, r.channels[c]);
        if (!finite(vb)) noteNonFinite(r.nonFiniteB, x, y, r.channels[c]);
        if (!finite(va) || !finite(vb)) {
          fails = warns = true;  // a NaN or Inf is over every threshold
          continue;
        }
        const double d = std::fabs(double(va) - double(vb));
        acc[c].add(d, x, y, r.channels[c]);
        all.add(d, x, y, r.channels[c]);
        fails = fails || over(d, va, vb, options.fail, options.failRelative);
        warns = warns || over(d, va, vb, options.warn, options.warnRelative);
      }
      r.failPixels += fails ? 1 : 0;
      r.warnPixels += warns ? 1 : 0;
    }
  }
  for (std::size_t c = 0; c < acc.size(); ++c) {
    acc[c].stats.channel = r.channels[c];
    r.perChannel.push_back(acc[c].finish());
  }
  all.stats.channel = "overall";
  r.overall = all.finish();
  r.failPercent = 100.0 * double(r.failPixels) / double(r.pixels);
  r.warnPercent = 100.0 * double(r.warnPixels) / double(r.pixels);

  const bool failed =
      (r.failPixels > options.allowFailures && r.failPercent > options.failPercent) ||
      r.overall.maxAbs > options.hardFail || r.nonFiniteA.count > 0 || r.nonFiniteB.count > 0;
  const bool warned = r.warnPercent > options.warnPercent || r.overall.maxAbs > options.hardWarn;
  r.status = failed   ? CompareStatus::Failure
             : warned ? CompareStatus::Warning
                      : CompareStatus::Pass;
  return r;
}

Image differenceImage(const Image& a, const Image& b, const std::vector<std::string>& channels,
                      float scale) {
  Image d = Image::withoutChannels(a.width(), a.height());
  d.setFrame(a.originX(), a.originY(), a.fullWidth(), a.fullHeight());
  for (const std::string& name : channels) {
    const ImageChannel* ca = a.findChannel(name);
    const ImageChannel* cb = b.findChannel(name);
    if (!ca || !cb || cb->values.size() != ca->values.size()) {
      throw InputError("differenceImage: channel '" + name + "' is not in both images");
    }
    ImageChannel& out = d.addChannel(name);
    for (std::size_t i = 0; i < out.values.size(); ++i) {
      out.values[i] = sameInfinity(ca->values[i], cb->values[i])
                          ? 0.0f
                          : std::fabs(ca->values[i] - cb->values[i]) * scale;
    }
  }
  return d;
}

namespace {

// The union of both data windows, and each image's values in it: 0 outside its own window and
// in channels past its own count, as OIIO's black wrap mode and idiff's channel padding give.
struct UnionWindow {
  int x0 = 0, y0 = 0, width = 0, height = 0, channels = 0;

  UnionWindow(const Image& a, const Image& b)
      : x0(std::min(a.originX(), b.originX())),
        y0(std::min(a.originY(), b.originY())),
        width(std::max(a.originX() + a.width(), b.originX() + b.width()) - x0),
        height(std::max(a.originY() + a.height(), b.originY() + b.height()) - y0),
        channels(int(std::max(a.channels().size(), b.channels().size()))) {}

  // (x, y) in data-window coordinates.
  static float value(const Image& image, int x, int y, int c) {
    const int ix = x - image.originX(), iy = y - image.originY();
    if (std::size_t(c) >= image.channels().size() || ix < 0 || iy < 0 || ix >= image.width() ||
        iy >= image.height()) {
      return 0.0f;
    }
    return image.channels()[std::size_t(c)]
        .values[std::size_t(iy) * std::size_t(image.width()) + std::size_t(ix)];
  }
};

}  // namespace

IdiffResult compareImagesIdiff(const Image& a, const Image& b, const CompareOptions& options) {
  // idiff reads its thresholds as float.
  const float failThresh = float(options.fail), warnThresh = float(options.warn);
  const float failRelative = float(options.failRelative);
  const float warnRelative = float(options.warnRelative);
  const UnionWindow window(a, b);
  IdiffResult r;
  r.width = window.width;
  r.height = window.height;
  r.channels = window.channels;
  r.pixels = std::max<std::uint64_t>(1, std::uint64_t(a.width()) * std::uint64_t(a.height()));

  float maxValue = 1.0f;  // the PSNR's peak: 1, or the largest |value| met
  double totalError = 0.0, totalSquared = 0.0;
  // ImageBufAlgo::compare sums the errors in batches of 4096 pixels.
  constexpr std::uint64_t kBatch = 4096;
  double batchError = 0.0, batchSquared = 0.0;
  std::uint64_t inBatch = 0;
  for (int y = window.y0; y < window.y0 + window.height; ++y) {
    for (int x = window.x0; x < window.x0 + window.width; ++x) {
      bool failed = false, warned = false;
      for (int c = 0; c < window.channels; ++c) {
        const float va = UnionWindow::value(a, x, y, c), vb = UnionWindow::value(b, x, y, c);
        if (!std::isfinite(va) || !std::isfinite(vb)) {
          // NaN matches NaN and an infinity matches any infinity (of either sign).
          if (std::isnan(va) == std::isnan(vb) && std::isinf(va) == std::isinf(vb)) continue;
          if (std::isfinite(r.maxError)) {
            // The first other non-finite pair makes the maximum inf and is not counted; the
            // later ones go on to the tests below.
            r.maxError = std::numeric_limits<float>::infinity();
            r.maxX = x;
            r.maxY = y;
            r.maxChannel = c;
            continue;
          }
        }
        const float absA = std::fabs(va), absB = std::fabs(vb);
        const float meanAbs = float(double(absA) * 0.5 + double(absB) * 0.5);
        maxValue = std::max(maxValue, std::max(absA, absB));
        const double d = std::fabs(va - vb);  // in float, as idiff
        const double relative = meanAbs > 0.0f ? d / double(meanAbs) : 0.0;
        batchError += d;
        batchSquared += d * d;
        // !(x <= t): a NaN is over every threshold.
        if (!(d <= r.maxError)) {
          r.maxError = d;
          r.maxX = x;
          r.maxY = y;
          r.maxChannel = c;
        }
        if (!warned && !(d <= double(warnThresh)) && !(relative <= double(warnRelative))) {
          ++r.warnPixels;
          warned = true;
        }
        if (!failed && !(d <= double(failThresh)) && !(relative <= double(failRelative))) {
          ++r.failPixels;
          failed = true;
        }
      }
      if (++inBatch == kBatch) {
        totalError += batchError;
        totalSquared += batchSquared;
        batchError = batchSquared = 0.0;
        inBatch = 0;
      }
    }
  }
  totalError += batchError;
  totalSquared += batchSquared;
  const double values = double(std::uint64_t(window.width) * std::uint64_t(window.height) *
                               std::uint64_t(window.channels));
  r.meanError = totalError / values;
  r.rmsError = std::sqrt(totalSquared / values);
  r.psnr = 20.0 * std::log10(double(maxValue) / r.rmsError);

  // idiff's verdict, in its order: within -allowfailures passes outright (so no warning either).
  const double pixels = double(r.pixels);
  if (r.failPixels <= options.allowFailures) {
    r.status = CompareStatus::Pass;
  } else if (double(r.failPixels) > double(float(options.failPercent)) / 100.0 * pixels ||
             r.maxError > double(float(options.hardFail))) {
    r.status = CompareStatus::Failure;
  } else if (double(r.warnPixels) > double(float(options.warnPercent)) / 100.0 * pixels ||
             r.maxError > double(float(options.hardWarn))) {
    r.status = CompareStatus::Warning;
  }
  return r;
}

Image idiffDifferenceImage(const Image& a, const Image& b, bool absolute, float scale) {
  const UnionWindow window(a, b);
  Image d = Image::withoutChannels(window.width, window.height);
  d.setFrame(window.x0, window.y0, std::max(a.fullWidth(), b.fullWidth()),
             std::max(a.fullHeight(), b.fullHeight()));
  const Image& more = b.channels().size() > a.channels().size() ? b : a;
  const int common = int(std::min(a.channels().size(), b.channels().size()));
  for (int c = 0; c < window.channels; ++c) {
    ImageChannel& out = d.addChannel(more.channels()[std::size_t(c)].name);
    std::size_t i = 0;
    for (int y = window.y0; y < window.y0 + window.height; ++y) {
      for (int x = window.x0; x < window.x0 + window.width; ++x, ++i) {
        float v = 0.0f;
        if (c < common) {
          v = UnionWindow::value(a, x, y, c) - UnionWindow::value(b, x, y, c);
          if (absolute) v = std::fabs(v);
        } else if (!absolute) {
          v = UnionWindow::value(more, x, y, c);  // ImageBufAlgo::sub copies it; absdiff: 0
        }
        out.values[i] = v * scale;
      }
    }
  }
  return d;
}

Image heatMapImage(const Image& a, const Image& b, const std::vector<std::string>& channels,
                   double scale, HeatMapScale mapping) {
  if (!(scale > 0.0) || !std::isfinite(scale)) scale = 1.0;
  const bool log = mapping == HeatMapScale::Log;
  const double bottom = log ? scale * std::pow(10.0, -kLogHeatMapDecades) : 0.0;
  // Position on the ramp: linear in m, or in log10(m) from `bottom` to `scale`.
  const auto position = [&](double m) {
    return log ? (m > bottom ? std::log10(m / bottom) / kLogHeatMapDecades : 0.0) : m / scale;
  };
  const std::string top = formatNumber(scale, 3);
  // The legend needs room for its labels whatever the image's width.
  constexpr int kLegendHeight = 5 * kFontScale + 14;
  const std::string low = log ? formatNumber(bottom, 3) : "0";
  const int labelWidth = int(std::max(top.size(), low.size())) * kGlyphAdvance;
  const int width = std::max(a.width(), 2 * labelWidth + 3 * kGlyphAdvance);
  const int height = a.height() + kLegendHeight;
  Image map(width, height);
  const Image diff = differenceImage(a, b, channels);
  for (int y = 0; y < a.height(); ++y) {
    for (int x = 0; x < a.width(); ++x) {
      const std::size_t i = std::size_t(y) * std::size_t(a.width()) + std::size_t(x);
      double m = 0.0;
      bool bad = false;
      for (const ImageChannel& c : diff.channels()) {
        const float v = c.values[i];
        if (!std::isfinite(v))
          bad = true;
        else
          m = std::max(m, double(v));
      }
      const Vec3f colour = bad ? Vec3f(1, 0, 1) : ramp(position(m));
      map.setBeauty(x, y, Vec4f(colour, 1.0f));
    }
  }
  // Legend: a ramp bar across the width, "0" under its left end, the scale under its right.
  const int barTop = a.height() + 2, barHeight = 8;
  for (int y = a.height(); y < height; ++y) {
    for (int x = 0; x < width; ++x) {
      Vec4f c(0, 0, 0, 1);
      if (y >= barTop && y < barTop + barHeight) {
        c = Vec4f(ramp(double(x) / double(std::max(1, width - 1))), 1.0f);
      }
      map.setBeauty(x, y, c);
    }
  }
  const int textTop = barTop + barHeight + 2;
  drawText(map, 1, textTop, low);
  drawText(map, width - int(top.size()) * kGlyphAdvance, textTop, top);
  return map;
}

std::string formatNumber(double value, int digits) {
  if (std::isnan(value)) return "nan";
  if (std::isinf(value)) return value > 0 ? "inf" : "-inf";
  char text[64];
  std::snprintf(text, sizeof text, "%.*g", digits, value);
  return text;
}

namespace {

// Numbers go in as doubles: nlohmann-json writes the shortest decimal that reads back as the
// same double, and NaN or an infinity as null.
nlohmann::ordered_json jsonStats(const ErrorStats& s) {
  return {{"channel", s.channel}, {"values", s.values},         {"meanAbsError", s.meanAbs},
          {"rmsError", s.rms},    {"maxAbsError", s.maxAbs},    {"maxX", s.maxX},
          {"maxY", s.maxY},       {"maxChannel", s.maxChannel}, {"psnr", s.psnr}};
}

nlohmann::ordered_json jsonNonFinite(const NonFinite& n) {
  nlohmann::ordered_json j = {{"count", n.count}};
  if (n.count > 0) {
    j["x"] = n.x;
    j["y"] = n.y;
    j["channel"] = n.channel;
  }
  return j;
}

const char* statusName(CompareStatus s) {
  switch (s) {
    case CompareStatus::Pass: return "pass";
    case CompareStatus::Warning: return "warning";
    case CompareStatus::Failure: return "failure";
    case CompareStatus::Mismatch: return "mismatch";
  }
  return "mismatch";
}

}  // namespace

std::string compareJson(const CompareResult& r, const std::string& pathA,
                        const std::string& pathB) {
  nlohmann::ordered_json j = {{"imageA", pathA},
                              {"imageB", pathB},
                              {"status", statusName(r.status)},
                              {"exitCode", int(r.status)}};
  if (r.status == CompareStatus::Mismatch) {
    j["mismatch"] = r.mismatch;
  } else {
    j["pixels"] = r.pixels;
    j["failPixels"] = r.failPixels;
    j["failPercent"] = r.failPercent;
    j["warnPixels"] = r.warnPixels;
    j["warnPercent"] = r.warnPercent;
    j["nonFiniteA"] = jsonNonFinite(r.nonFiniteA);
    j["nonFiniteB"] = jsonNonFinite(r.nonFiniteB);
    j["channels"] = nlohmann::ordered_json::array();
    for (const ErrorStats& c : r.perChannel) j["channels"].push_back(jsonStats(c));
    j["overall"] = jsonStats(r.overall);
    j["notes"] = r.notes;
  }
  // A path that is not UTF-8 gets U+FFFD for its invalid bytes: JSON text is UTF-8.
  return j.dump(2, ' ', false, nlohmann::ordered_json::error_handler_t::replace) + "\n";
}

}  // namespace crossray
