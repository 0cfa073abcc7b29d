// crossray check SCENE...: renders each scene through both pipelines in comparison mode
// (max depth 0, 1 sample at pixel centres, the same shadow setting) and compares them in two
// stages (docs/comparison.md, "crossray check"):
//   1. pipeline agreement: the tracer traces the very tessellation the rasterizer draws;
//   2. analytic agreement: the tracer's exact shapes against the rasterizer's tessellation at
//      increasing levels; the error must fall at the rate of a second-order approximation.
// Exit codes as diff's (idiff's): 0 pass, 1 warning or usage error, 2 failure, 3 mismatch,
// 4 file error (a scene that cannot be read or is not valid, or an output that cannot be
// written).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include "accel/embree_isa.hpp"
#include "cli/args.hpp"
#include "cli/commands.hpp"
#include "cli/render_output.hpp"
#include "image/compare.hpp"
#include "image/html_report.hpp"
#include "image/image_io.hpp"
#include "math/errors.hpp"
#include "raster/raster_render.hpp"
#include "scene/scene_loader.hpp"
#include "trace/render.hpp"
#include "trace/tessellated_scene.hpp"

namespace crossray::cli {

namespace {

constexpr int kExitFileError = 4;
constexpr int kMaxSide = 32768;

// Stage 1 criteria (docs/comparison.md): over the pixels off silhouettes, the mean absolute
// error (RGB) below kStage1MeanRelative times the image's mean value, and at least
// kStage1WithinPercent % of them with every RGB channel within kStage1PixelTolerance. The
// mean leaves silhouettes out because a silhouette pixel may legitimately show the other
// object (llvmpipe snaps vertices to 1/256 pixel; the tracer intersects in float at the exact
// centre): a handful of them would outweigh the whole image's shading error.
constexpr double kStage1MeanRelative = 1e-4;
constexpr double kStage1PixelTolerance = 1e-3;
constexpr double kStage1WithinPercent = 99.5;
// Textured scenes: llvmpipe approximates the level of detail (7.20) it computes from exactly
// the derivatives the tracer computes (measured: lambda lower by up to 0.05), and the two
// levels' trilinear blend (7.21) differs where the texture changes between levels, i.e. where
// the image has detail. Each channel may therefore also differ by kTextureDetail times the
// image's local detail there: the largest difference of that channel to the 4 neighbours in
// the traced image. Measured over the textured scenes: 99.5 % of pixels need at most 0.06 of
// it, 99.9 % 0.14; 1/4 leaves room for other llvmpipe builds. The mean criterion then applies
// to what exceeds it. A pixel shifted by a pixel (a broken camera) differs by the whole local
// detail and still fails (docs/comparison.md).
constexpr double kTextureDetail = 0.25;
// Stage 2: a second-order approximation's error falls 4x per doubling of the level once the
// facets are small against the scene's distances. Every judged step must fall by at least
// kStage2MinFall, and the finest judged step (the asymptotic rate) by kStage2MinRatio.
// Steps whose previous error is already below kStage2Floor times the image's mean are not
// judged: there the float rounding of the raster path (stage 1's residual) dominates.
constexpr double kStage2MinRatio = 3.0;
constexpr double kStage2MinFall = 1.5;
constexpr double kStage2Floor = 1e-4;
// Stage 1's residual (the same tessellation through both pipelines) is what stage 2's error
// falls to at fine levels; the rate is judged only while the error is over this many times it.
constexpr double kStage2Stage1Margin = 3.0;

// Test-only fault injection (CROSSRAY_CHECK_FAULT, documented as test-only in
// docs/comparison.md) so the tests can show that check catches a broken pipeline.
enum class Fault { None, ShiftCamera, Attenuation };

Fault faultFromEnvironment() {
  const char* v = std::getenv("CROSSRAY_CHECK_FAULT");
  if (!v || !*v) return Fault::None;
  const std::string s = v;
  if (s == "shift-camera") return Fault::ShiftCamera;
  if (s == "attenuation") return Fault::Attenuation;
  throw UsageError("check: CROSSRAY_CHECK_FAULT must be shift-camera or attenuation, got '" + s + "'");
}

// The planes both pipelines produce, in one form: RGB and object id, row 0 on top.
struct Planes {
  int width = 0, height = 0;
  std::vector<Vec3f> rgb;
  std::vector<std::uint32_t> id;
};

Planes planesOf(const FrameBuffer& f) {
  Planes p{f.window.width(), f.window.height(), {}, f.objectId};
  p.rgb.reserve(f.rgba.size());
  for (const Vec4f& c : f.rgba) p.rgb.emplace_back(c.r, c.g, c.b);
  return p;
}

Planes planesOf(const RasterFrame& f) {
  Planes p{f.width, f.height, {}, f.objectId};
  p.rgb.reserve(f.rgba.size());
  for (const Vec4f& c : f.rgba) p.rgb.emplace_back(c.r, c.g, c.b);
  return p;
}

// The fault: every raster plane moved one pixel right, as a camera whose principal point is
// off by one pixel (the leftmost column repeats).
void shiftRight(RasterFrame& f) {
  for (int y = 0; y < f.height; ++y) {
    for (int x = f.width - 1; x > 0; --x) {
      const std::size_t i = std::size_t(y) * std::size_t(f.width) + std::size_t(x);
      f.rgba[i] = f.rgba[i - 1];
      f.depth[i] = f.depth[i - 1];
      f.normal[i] = f.normal[i - 1];
      f.albedo[i] = f.albedo[i - 1];
      f.objectId[i] = f.objectId[i - 1];
    }
  }
}

// A pixel is on a silhouette when its 3x3 neighbourhood (clipped at the image border) holds
// more than one object id in either image.
std::vector<bool> silhouetteMask(const Planes& a, const Planes& b) {
  std::vector<bool> mask(a.id.size(), false);
  for (int y = 0; y < a.height; ++y) {
    for (int x = 0; x < a.width; ++x) {
      const std::size_t i = std::size_t(y) * std::size_t(a.width) + std::size_t(x);
      bool edge = false;
      for (int dy = -1; dy <= 1 && !edge; ++dy) {
        for (int dx = -1; dx <= 1 && !edge; ++dx) {
          const int nx = x + dx, ny = y + dy;
          if (nx < 0 || ny < 0 || nx >= a.width || ny >= a.height) continue;
          const std::size_t j = std::size_t(ny) * std::size_t(a.width) + std::size_t(nx);
          edge = a.id[j] != a.id[i] || b.id[j] != b.id[i];
        }
      }
      mask[i] = edge;
    }
  }
  return mask;
}

double maxChannelDifference(const Vec3f& a, const Vec3f& b) {
  return std::max({std::fabs(double(a.x) - b.x), std::fabs(double(a.y) - b.y),
                   std::fabs(double(a.z) - b.z)});
}

double meanValue(const Planes& p) {
  double sum = 0.0;
  for (const Vec3f& c : p.rgb) sum += double(c.x) + c.y + c.z;
  return p.rgb.empty() ? 0.0 : sum / (3.0 * double(p.rgb.size()));
}

struct Stage1 {
  double imageMean = 0.0;
  double meanAbs = 0.0, meanRelative = 0.0;        // off silhouettes: the criterion
  double meanAbsAll = 0.0, meanRelativeAll = 0.0;  // every pixel: for information
  double meanDifferenceAll = 0.0;  // every pixel, without the textured allowance
  // The same on stage 2's pixels (curved objects off silhouettes): stage 2's floor.
  double meanDifferenceCurved = 0.0;
  std::uint64_t pixels = 0, silhouettePixels = 0, interiorPixels = 0, withinPixels = 0;
  std::uint64_t silhouetteOver = 0;  // silhouette pixels over the tolerance (information)
  double withinPercent = 100.0;
  double interiorMaxAbs = 0.0;
  int maxX = 0, maxY = 0;
  std::uint64_t nonFinite = 0;
  std::size_t triangles = 0;
  bool textured = false;  // the textured criteria (kTextureDetail) applied
  bool meanOk = false, pixelsOk = false, pass = false;
};

// The largest difference of each channel of pixel i to its 4 neighbours (clipped at the border).
Vec3 localDetail(const Planes& p, int x, int y) {
  const Vec3f& c = p.rgb[std::size_t(y) * std::size_t(p.width) + std::size_t(x)];
  Vec3 detail(0.0);
  const int offsets[4][2] = {{1, 0}, {-1, 0}, {0, 1}, {0, -1}};
  for (const auto& o : offsets) {
    const int nx = x + o[0], ny = y + o[1];
    if (nx < 0 || ny < 0 || nx >= p.width || ny >= p.height) continue;
    const Vec3f& n = p.rgb[std::size_t(ny) * std::size_t(p.width) + std::size_t(nx)];
    detail = glm::max(detail, glm::abs(Vec3(n) - Vec3(c)));
  }
  return detail;
}

// textured: allow kTextureDetail times the local detail per channel (above). curved: the
// objects stage 2 measures (curvedObjects), for the mean difference on their pixels.
Stage1 compareStage1(const Planes& t, const Planes& r, bool textured, const std::vector<bool>& curved) {
  Stage1 s;
  s.textured = textured;
  s.pixels = t.rgb.size();
  s.imageMean = meanValue(t);
  const std::vector<bool> silhouette = silhouetteMask(t, r);
  double sumAll = 0.0, sum = 0.0, sumDifference = 0.0, sumCurved = 0.0;
  std::uint64_t curvedPixels = 0;
  for (std::size_t i = 0; i < t.rgb.size(); ++i) {
    const Vec3f &a = t.rgb[i], &b = r.rgb[i];
    if (!std::isfinite(a.x + a.y + a.z) || !std::isfinite(b.x + b.y + b.z)) {
      ++s.nonFinite;
      continue;
    }
    const Vec3 allowed = textured ? kTextureDetail * localDetail(t, int(i % std::size_t(t.width)),
                                                                 int(i / std::size_t(t.width)))
                                  : Vec3(0.0);
    const Vec3 difference = glm::abs(Vec3(a) - Vec3(b));
    const Vec3 excess = glm::max(difference - allowed, Vec3(0.0));
    const double e = excess.x + excess.y + excess.z;
    sumDifference += difference.x + difference.y + difference.z;
    if (!silhouette[i] && t.id[i] == r.id[i] && t.id[i] < curved.size() && curved[t.id[i]]) {
      sumCurved += difference.x + difference.y + difference.z;
      ++curvedPixels;
    }
    const double d = std::max({excess.x, excess.y, excess.z});
    sumAll += e;
    if (silhouette[i]) {
      ++s.silhouettePixels;
      if (d > kStage1PixelTolerance) ++s.silhouetteOver;
      continue;
    }
    ++s.interiorPixels;
    sum += e;
    if (d <= kStage1PixelTolerance) ++s.withinPixels;
    if (d > s.interiorMaxAbs) {
      s.interiorMaxAbs = d;
      s.maxX = int(i % std::size_t(t.width));
      s.maxY = int(i / std::size_t(t.width));
    }
  }
  const auto relative = [&](double m) { return s.imageMean > 0.0 ? m / s.imageMean : (m > 0.0 ? kInfinity : 0.0); };
  s.meanAbs = s.interiorPixels ? sum / (3.0 * double(s.interiorPixels)) : 0.0;
  s.meanRelative = relative(s.meanAbs);
  s.meanAbsAll = s.pixels ? sumAll / (3.0 * double(s.pixels)) : 0.0;
  s.meanDifferenceAll = s.pixels ? sumDifference / (3.0 * double(s.pixels)) : 0.0;
  s.meanDifferenceCurved = curvedPixels ? sumCurved / (3.0 * double(curvedPixels)) : 0.0;
  s.meanRelativeAll = relative(s.meanAbsAll);
  s.withinPercent = s.interiorPixels ? 100.0 * double(s.withinPixels) / double(s.interiorPixels) : 100.0;
  s.meanOk = s.meanRelative < kStage1MeanRelative;
  s.pixelsOk = s.withinPercent >= kStage1WithinPercent;
  s.pass = s.meanOk && s.pixelsOk && s.nonFinite == 0;
  return s;
}

struct Stage2Row {
  int level = 0;
  std::size_t triangles = 0;
  std::uint64_t pixels = 0;  // compared: the same curved object in both, off silhouettes
  double meanAbs = 0.0, maxAbs = 0.0;
  double ratio = 0.0;  // previous meanAbs / this one; 0 for the first level
  bool judged = false, pass = true;
};

struct Stage2 {
  bool skipped = false;  // no untextured curved analytic shape in the scene
  double imageMean = 0.0;
  double floor = 0.0;  // previous errors at or below it are not judged
  std::vector<Stage2Row> rows;
  std::uint64_t nonFinite = 0;
  bool pass = true;
};

// Objects whose tessellation depends on the level (flat shapes ignore it beyond 1, meshes
// have none): only their pixels measure the tessellation error. Textured ones are left out:
// their error is dominated by texture filtering, which does not fall with the level
// (llvmpipe's level-of-detail approximation, stage 1's textured allowance), so it would hide
// the rate stage 2 judges (docs/comparison.md).
std::vector<bool> curvedObjects(const SceneDesc& scene) {
  std::vector<bool> curved(scene.objects.size() + 1, false);
  for (std::size_t i = 0; i < scene.objects.size(); ++i) {
    const ObjectDesc& o = scene.objects[i];
    const ShapePtr& shape = o.shape;
    curved[i + 1] = shape && !scene.materials[o.material].hasMaps() &&
                    shape->tessellate(2).triangleCount() != shape->tessellate(4).triangleCount();
  }
  return curved;
}

Stage2Row compareStage2(const Planes& t, const Planes& r, const std::vector<bool>& curved,
                        std::uint64_t& nonFinite) {
  Stage2Row row;
  const std::vector<bool> silhouette = silhouetteMask(t, r);
  double sum = 0.0;
  for (std::size_t i = 0; i < t.rgb.size(); ++i) {
    if (silhouette[i] || t.id[i] != r.id[i] || t.id[i] >= curved.size() || !curved[t.id[i]]) continue;
    const Vec3f &a = t.rgb[i], &b = r.rgb[i];
    if (!std::isfinite(a.x + a.y + a.z) || !std::isfinite(b.x + b.y + b.z)) {
      ++nonFinite;
      continue;
    }
    ++row.pixels;
    sum += std::fabs(double(a.x) - b.x) + std::fabs(double(a.y) - b.y) + std::fabs(double(a.z) - b.z);
    row.maxAbs = std::max(row.maxAbs, maxChannelDifference(a, b));
  }
  row.meanAbs = row.pixels ? sum / (3.0 * double(row.pixels)) : 0.0;
  return row;
}

std::vector<int> parseLevels(const std::string& text) {
  std::vector<int> levels;
  std::istringstream in(text);
  std::string item;
  while (std::getline(in, item, ',')) {
    char* end = nullptr;
    const long v = std::strtol(item.c_str(), &end, 10);
    if (item.empty() || *end != '\0' || v < 1 || v > 256) {
      throw UsageError("check: --levels needs integers in [1, 256], got '" + item + "' in '" + text + "'");
    }
    if (!levels.empty() && v <= levels.back()) {
      throw UsageError("check: --levels must increase, got '" + text + "'");
    }
    levels.push_back(int(v));
  }
  if (levels.size() < 2) throw UsageError("check: --levels needs at least two levels, got '" + text + "'");
  return levels;
}

std::string num(double v) { return formatNumber(v, 9); }
std::string jnum(double v) { return std::isfinite(v) ? formatNumber(v, 9) : "null"; }

struct SceneReport {
  std::string path;
  bool loaded = false;
  std::string error;
  int width = 0, height = 0;
  bool shadows = false;
  bool runStage1 = false, runStage2 = false;
  int stage1Level = 0;  // the scene's default level (per-object levels may differ)
  Stage1 stage1;
  Stage2 stage2;
  int exitCode = 0;
  std::vector<ReportImage> thumbnails;  // for --report: stage 1's images, else stage 2's finest
};

Image heatMap(const Image& trace, const Image& raster) {
  const std::vector<std::string> rgb = {"R", "G", "B"};
  const CompareResult c = compareImages(trace, raster, CompareOptions{rgb});
  return heatMapImage(trace, raster, rgb, c.overall.maxAbs);
}

// Keeps the images of one comparison: in the -o folder (EXRs and the heat map) and as the
// report's thumbnails.
void keepImages(const std::optional<std::filesystem::path>& dir, bool forReport, const std::string& stem,
                const std::string& caption, const Image& trace, const Image& raster, SceneReport& report) {
  if (!dir && !forReport) return;
  const Image heat = heatMap(trace, raster);
  if (dir) {
    writeImage((*dir / (stem + "-trace.exr")).string(), trace);
    writeImage((*dir / (stem + "-raster.exr")).string(), raster);
    WriteOptions write;
    write.view = "Raw";  // the heat map's colours are display values already
    writeImage((*dir / (stem + "-heat.png")).string(), heat, write);
  }
  if (forReport) {
    report.thumbnails = {renderThumbnail(trace, "trace, " + caption), renderThumbnail(raster, "raster, " + caption),
                         displayValuesThumbnail(heat, "|trace - raster| (max channel), " + caption)};
  }
}

const std::vector<Aov> kAovs = {Aov::ObjectId};

void printStage1(const SceneReport& s) {
  const Stage1& r = s.stage1;
  std::printf("  stage 1 (pipeline agreement, tessellation %s%d, %zu triangles): %s\n",
              "level ", s.stage1Level, r.triangles, r.pass ? "PASS" : "FAILURE");
  std::printf("    mean abs off silhouettes %s = %s of the image mean %s (limit %s)%s\n",
              formatNumber(r.meanAbs).c_str(), formatNumber(r.meanRelative).c_str(),
              formatNumber(r.imageMean).c_str(), formatNumber(kStage1MeanRelative).c_str(),
              r.meanOk ? "" : "  <- over");
  std::printf("    (every pixel: mean abs %s = %s of the mean; %llu of %llu silhouette pixels over %s)\n",
              formatNumber(r.meanAbsAll).c_str(), formatNumber(r.meanRelativeAll).c_str(),
              static_cast<unsigned long long>(r.silhouetteOver), static_cast<unsigned long long>(r.silhouettePixels),
              formatNumber(kStage1PixelTolerance).c_str());
  std::printf("    %llu of %llu pixels off silhouettes (%s%%) within %s (limit %s%%)%s; max abs %s at (%d, %d)\n",
              static_cast<unsigned long long>(r.withinPixels), static_cast<unsigned long long>(r.interiorPixels),
              formatNumber(r.withinPercent).c_str(), formatNumber(kStage1PixelTolerance).c_str(),
              formatNumber(kStage1WithinPercent).c_str(), r.pixelsOk ? "" : "  <- under",
              formatNumber(r.interiorMaxAbs).c_str(), r.maxX, r.maxY);
  if (r.textured) {
    std::printf("    (textured: differences counted beyond %s x each channel's local detail)\n",
                formatNumber(kTextureDetail).c_str());
  }
  if (r.nonFinite) std::printf("    %llu pixels NaN or Inf\n", static_cast<unsigned long long>(r.nonFinite));
}

void printStage2(const SceneReport& s) {
  const Stage2& r = s.stage2;
  if (r.skipped) {
    std::printf("  stage 2 (analytic agreement): skipped, no untextured curved analytic shape\n");
    return;
  }
  std::printf("  stage 2 (analytic agreement: every step falls >= %sx, the finest >= %sx, while the error is "
              "over %s: %s of the image mean %s or 3x stage 1's mean difference there): %s\n",
              formatNumber(kStage2MinFall).c_str(), formatNumber(kStage2MinRatio).c_str(), formatNumber(r.floor).c_str(),
              formatNumber(kStage2Floor).c_str(), formatNumber(r.imageMean).c_str(), r.pass ? "PASS" : "FAILURE");
  std::printf("    %6s %10s %9s %13s %13s %8s\n", "level", "triangles", "pixels", "mean abs", "max abs", "ratio");
  for (const Stage2Row& row : r.rows) {
    std::printf("    %6d %10zu %9llu %13s %13s %8s%s\n", row.level, row.triangles,
                static_cast<unsigned long long>(row.pixels), formatNumber(row.meanAbs).c_str(),
                formatNumber(row.maxAbs).c_str(), row.ratio > 0.0 ? formatNumber(row.ratio, 4).c_str() : "-",
                !row.judged ? (row.ratio > 0.0 ? "  (at the floor)" : "") : (row.pass ? "" : "  <- too slow"));
  }
  if (r.nonFinite) std::printf("    %llu pixels NaN or Inf\n", static_cast<unsigned long long>(r.nonFinite));
}

std::string sceneJson(const SceneReport& s) {
  std::ostringstream o;
  o << "{\"scene\": " << jsonString(s.path);
  if (!s.loaded) {
    o << ", \"error\": " << jsonString(s.error) << ", \"exitCode\": " << s.exitCode << "}";
    return o.str();
  }
  o << ", \"width\": " << s.width << ", \"height\": " << s.height
    << ", \"shadows\": " << (s.shadows ? "true" : "false");
  if (s.runStage1) {
    const Stage1& r = s.stage1;
    o << ", \"stage1\": {\"pass\": " << (r.pass ? "true" : "false") << ", \"level\": " << s.stage1Level
      << ", \"triangles\": " << r.triangles << ", \"imageMean\": " << jnum(r.imageMean)
      << ", \"meanAbsError\": " << jnum(r.meanAbs) << ", \"meanRelative\": " << jnum(r.meanRelative)
      << ", \"meanAbsErrorAllPixels\": " << jnum(r.meanAbsAll)
      << ", \"meanRelativeAllPixels\": " << jnum(r.meanRelativeAll)
      << ", \"silhouettePixelsOver\": " << r.silhouetteOver
      << ", \"meanRelativeLimit\": " << num(kStage1MeanRelative) << ", \"pixels\": " << r.pixels
      << ", \"silhouettePixels\": " << r.silhouettePixels << ", \"interiorPixels\": " << r.interiorPixels
      << ", \"withinPixels\": " << r.withinPixels << ", \"withinPercent\": " << jnum(r.withinPercent)
      << ", \"pixelTolerance\": " << num(kStage1PixelTolerance)
      << ", \"withinPercentLimit\": " << num(kStage1WithinPercent)
      << ", \"interiorMaxAbsError\": " << jnum(r.interiorMaxAbs) << ", \"maxX\": " << r.maxX
      << ", \"maxY\": " << r.maxY << ", \"textured\": " << (r.textured ? "true" : "false")
      << ", \"textureDetailAllowance\": " << num(r.textured ? kTextureDetail : 0.0)
      << ", \"nonFinite\": " << r.nonFinite << "}";
  }
  if (s.runStage2) {
    const Stage2& r = s.stage2;
    o << ", \"stage2\": {\"pass\": " << (r.pass ? "true" : "false")
      << ", \"skipped\": " << (r.skipped ? "true" : "false") << ", \"imageMean\": " << jnum(r.imageMean)
      << ", \"minRatio\": " << num(kStage2MinRatio) << ", \"minFall\": " << num(kStage2MinFall) << ", \"floor\": " << num(r.floor) << ", \"floorRelative\": " << num(kStage2Floor)
      << ", \"nonFinite\": " << r.nonFinite << ", \"levels\": [";
    for (std::size_t i = 0; i < r.rows.size(); ++i) {
      const Stage2Row& row = r.rows[i];
      o << (i ? ", " : "") << "{\"level\": " << row.level << ", \"triangles\": " << row.triangles
        << ", \"pixels\": " << row.pixels << ", \"meanAbsError\": " << jnum(row.meanAbs)
        << ", \"maxAbsError\": " << jnum(row.maxAbs) << ", \"ratio\": " << (i ? jnum(row.ratio) : "null")
        << ", \"judged\": " << (row.judged ? "true" : "false") << ", \"pass\": " << (row.pass ? "true" : "false")
        << "}";
    }
    o << "]}";
  }
  o << ", \"exitCode\": " << s.exitCode << "}";
  return o.str();
}

// The report's entry for a scene. Severity: the worst criterion's value over its limit (1 at
// the limit, larger when worse).
ReportEntry reportEntry(const SceneReport& s) {
  ReportEntry e;
  e.title = s.path;
  e.images = s.thumbnails;
  if (!s.loaded || !s.error.empty()) {
    e.status = ReportStatus::Error;
    e.message = s.error;
    return e;
  }
  e.status = s.exitCode == 0 ? ReportStatus::Pass : ReportStatus::Failure;
  e.metrics.push_back({"size", std::to_string(s.width) + " x " + std::to_string(s.height), false});
  e.metrics.push_back({"shadows", s.shadows ? "on" : "off", false});
  if (s.runStage1) {
    const Stage1& r = s.stage1;
    e.metrics.push_back({"stage 1", std::string(r.pass ? "pass" : "FAILURE") + " (level " +
                                        std::to_string(s.stage1Level) + ", " + std::to_string(r.triangles) +
                                        " triangles)",
                         !r.pass});
    e.metrics.push_back({"mean abs / image mean (limit " + formatNumber(kStage1MeanRelative) + ")",
                         formatNumber(r.meanRelative), !r.meanOk});
    e.metrics.push_back({"% off silhouettes within " + formatNumber(kStage1PixelTolerance) + " (limit " +
                             formatNumber(kStage1WithinPercent) + ")",
                         formatNumber(r.withinPercent), !r.pixelsOk});
    e.metrics.push_back({"max abs off silhouettes", formatNumber(r.interiorMaxAbs) + " at (" +
                                                        std::to_string(r.maxX) + ", " + std::to_string(r.maxY) + ")",
                         false});
    if (r.nonFinite) e.metrics.push_back({"NaN or Inf pixels", std::to_string(r.nonFinite), true});
    e.severity = std::max({e.severity, r.meanRelative / kStage1MeanRelative,
                           (100.0 - r.withinPercent) / (100.0 - kStage1WithinPercent)});
  }
  if (s.runStage2) {
    const Stage2& r = s.stage2;
    e.metrics.push_back({"stage 2", r.skipped ? "skipped (no untextured curved analytic shape)" : (r.pass ? "pass" : "FAILURE"),
                         !r.pass});
    if (!r.skipped) {
      ReportTable t{"stage 2: analytic shapes against the tessellation", {"level", "triangles", "pixels", "mean abs", "max abs", "ratio", ""}, {}};
      for (const Stage2Row& row : r.rows) {
        t.rows.push_back({std::to_string(row.level), std::to_string(row.triangles), std::to_string(row.pixels),
                          formatNumber(row.meanAbs), formatNumber(row.maxAbs),
                          row.ratio > 0.0 ? formatNumber(row.ratio, 4) : "-",
                          !row.judged ? (row.ratio > 0.0 ? "at the floor" : "") : (row.pass ? "ok" : "too slow")});
        if (row.judged && row.ratio > 0.0) e.severity = std::max(e.severity, kStage2MinFall / row.ratio);
      }
      e.tables.push_back(std::move(t));
    }
  }
  return e;
}

}  // namespace

int runCheck(int argc, char** argv) {
  Args args("check", "crossray check SCENE.yaml... [options]",
            "Renders each scene through the ray tracer and the rasterizer in comparison mode\n"
            "(max depth 0, 1 sample at pixel centres, shadows off unless --shadows on) and\n"
            "compares them. Stage 1 (pipeline agreement): the tracer traces the very\n"
            "tessellation the rasterizer draws; the mean absolute error must be below 1e-4 of\n"
            "the image's mean and 99.5% of the pixels off silhouettes within 1e-3. Stage 2\n"
            "(analytic agreement): the exact shapes against the rasterizer's tessellation at\n"
            "increasing levels; the error on curved shapes must fall at least 3x per step.\n"
            "See docs/comparison.md.\n\n"
            "Exit codes (diff's): 0 pass, 1 warning (or a usage error), 2 failure, 3 mismatch,\n"
            "4 file error (a scene that cannot be read or is invalid, an unwritable -o).",
            {
                {"stage", "1|2|all", "which stages to run (default all)"},
                {"tessellation", "N", "stage 1: tessellation level of every analytic shape "
                                      "(default: the scene's levels)"},
                {"levels", "LIST", "stage 2: increasing levels (default 4,8,16,32,64)"},
                {"width", "N", "override the film width (check at reduced size)"},
                {"height", "N", "override the film height"},
                {"shadows", "on|off", "shadow setting of both pipelines (default off: shadow "
                                      "maps and shadow rays differ at shadow edges)"},
                {"shadow-map-size", "N", "raster shadow-map side with --shadows on (default 2048)"},
                {"threads", "N", "threads of both pipelines; the images do not change"},
                {"output", "DIR", "-o: keep the images and heat maps in this folder"},
                {"json", "", "print the results as JSON on stdout instead of the table"},
                {"report", "FILE.html", "write one self-contained HTML page: per scene the trace and "
                                        "raster images, the heat map, the metrics, worst first"},
            });
  if (!args.parse(argc, argv)) return kExitSuccess;
  if (args.positionals().empty()) throw UsageError("check: expected at least one scene file");
  const std::string stage = args.value("stage").value_or("all");
  if (stage != "1" && stage != "2" && stage != "all") {
    throw UsageError("check: --stage must be 1, 2 or all, got '" + stage + "'");
  }
  const bool stage1 = stage != "2", stage2 = stage != "1";
  const auto tessellation = args.intValue("tessellation", 1, 256);
  const std::vector<int> levels = parseLevels(args.value("levels").value_or("4,8,16,32,64"));
  const auto width = args.intValue("width", 1, kMaxSide);
  const auto height = args.intValue("height", 1, kMaxSide);
  const auto threads = args.intValue("threads", 1, 1024);
  const auto shadowMapSize = args.intValue("shadow-map-size", 1, 65536);
  bool shadows = false;
  if (const auto s = args.value("shadows")) {
    if (*s != "on" && *s != "off") throw UsageError("check: --shadows must be on or off, got '" + *s + "'");
    shadows = *s == "on";
  }
  const Fault fault = faultFromEnvironment();
  const bool json = args.has("json");
  const auto output = args.value("output");
  std::optional<std::filesystem::path> outDir;
  if (output) {
    std::error_code ec;
    outDir = *output;
    std::filesystem::create_directories(*outDir, ec);
    if (ec || !std::filesystem::is_directory(*outDir)) {
      std::cerr << "crossray check: file error: cannot create the folder " << *output << "\n";
      return kExitFileError;
    }
  }
  const auto reportPath = args.value("report");
  if (reportPath) {
    // Refused before anything is rendered: a long check must not end in an unwritable page.
    const std::filesystem::path folder = std::filesystem::path(*reportPath).parent_path();
    std::error_code ec;
    if (!folder.empty() && !std::filesystem::is_directory(folder, ec)) {
      std::cerr << "crossray check: file error: --report " << *reportPath << ": the folder " << folder.string()
                << " does not exist\n";
      return kExitFileError;
    }
  }

  TraceOptions traceOptions;
  traceOptions.threads = threads.value_or(0);
  traceOptions.embreeIsaConfig = embreeIsaConfigFromEnvironment();
  RasterOptions rasterOptions;
  rasterOptions.threads = threads.value_or(0);
  rasterOptions.shadowMapSize = shadowMapSize.value_or(2048);

  std::vector<SceneReport> reports;
  int exitCode = 0;
  for (const std::string& path : args.positionals()) {
    SceneReport report;
    report.path = path;
    report.runStage1 = stage1;
    report.runStage2 = stage2;
    SceneDesc scene;
    try {
      scene = loadScene(path);
      if (width || height) resizeFilm(scene, width.value_or(scene.film.width), height.value_or(scene.film.height));
    } catch (const InputError& e) {
      report.error = e.what();
      report.exitCode = kExitFileError;
      std::cerr << "crossray check: file error: " << e.what() << "\n";
      exitCode = std::max(exitCode, report.exitCode);
      reports.push_back(report);
      continue;
    }
    report.loaded = true;
    // Comparison mode: the direct-lighting image at pixel centres (docs/pipelines.md).
    scene.settings.maxDepth = 0;
    scene.settings.shadows = shadows;
    scene.film.samplesPerPixel = 1;
    report.width = scene.film.width;
    report.height = scene.film.height;
    report.shadows = shadows;
    SceneDesc traced = scene;
    if (fault == Fault::Attenuation) {
      // The fault: the tracer's point and spot lights 1% weaker (kc, 7.3).
      for (LightDesc& light : traced.lights) light.attenuation.x *= 1.01;
    }
    const std::string stem = std::filesystem::path(path).stem().string();
    try {
      if (stage1) {
        const std::optional<int> override = tessellation;
        report.stage1Level = tessellation.value_or(scene.settings.tessellationLevel);
        const SceneDesc meshes = tessellateAnalyticShapes(
            traced, [&](const SceneDesc& s, const ObjectDesc& o) { return tessellationLevelFor(s, o, override); });
        const TraceResult t = traceScene(meshes, traceOptions);
        RasterOptions ro = rasterOptions;
        ro.tessellationLevel = tessellation;
        RasterResult r = rasterScene(scene, ro);
        if (fault == Fault::ShiftCamera) shiftRight(r.frame);
        report.stage1 =
            compareStage1(planesOf(t.frame), planesOf(r.frame), sceneSamplesTextures(scene), curvedObjects(scene));
        report.stage1.triangles = r.triangles;
        keepImages(outDir, reportPath.has_value(), stem + "-stage1", "stage 1", toImage(t.frame, kAovs),
                   toImage(r.frame, kAovs), report);
      }
      if (stage2) {
        const std::vector<bool> curved = curvedObjects(scene);
        report.stage2.skipped = std::find(curved.begin(), curved.end(), true) == curved.end();
        if (!report.stage2.skipped) {
          const TraceResult t = traceScene(traced, traceOptions);
          const Planes tp = planesOf(t.frame);
          report.stage2.imageMean = meanValue(tp);
          // Below the pipelines' own disagreement on one tessellation (stage 1's mean difference
          // on the same pixels, times kStage2Stage1Margin: a textured scene's residual does not
          // fall with the level) the rate is not judged.
          const double stage2Floor = std::max(kStage2Floor * report.stage2.imageMean,
                                              stage1 ? kStage2Stage1Margin * report.stage1.meanDifferenceCurved : 0.0);
          report.stage2.floor = stage2Floor;
          const Image traceImage = toImage(t.frame, kAovs);
          for (int level : levels) {
            RasterOptions ro = rasterOptions;
            ro.tessellationLevel = level;
            RasterResult r = rasterScene(scene, ro);
            if (fault == Fault::ShiftCamera) shiftRight(r.frame);
            Stage2Row row = compareStage2(tp, planesOf(r.frame), curved, report.stage2.nonFinite);
            row.level = level;
            row.triangles = r.triangles;
            if (!report.stage2.rows.empty()) {
              const Stage2Row& previous = report.stage2.rows.back();
              row.ratio = row.meanAbs > 0.0 ? previous.meanAbs / row.meanAbs : kInfinity;
              row.judged = previous.meanAbs > stage2Floor;
              row.pass = !row.judged || row.ratio >= kStage2MinFall;
            }
            report.stage2.rows.push_back(row);
            // The report shows stage 1's images; without stage 1, the finest level's.
            const bool forReport = reportPath && !stage1 && level == levels.back();
            keepImages(outDir, forReport, stem + "-stage2-level" + std::to_string(level),
                       "stage 2 level " + std::to_string(level), traceImage, toImage(r.frame, kAovs), report);
          }
          // The finest judged step must show the asymptotic rate.
          Stage2Row* finest = nullptr;
          for (Stage2Row& row : report.stage2.rows) {
            if (row.judged) finest = &row;
          }
          if (finest && finest->ratio < kStage2MinRatio) finest->pass = false;
          for (const Stage2Row& row : report.stage2.rows) report.stage2.pass = report.stage2.pass && row.pass;
          if (report.stage2.nonFinite) report.stage2.pass = false;
        }
      }
    } catch (const InputError& e) {
      // Invalid for these pipelines (too many lights for the raster path, a bad level, an
      // output that cannot be written): the scene cannot be checked.
      report.error = e.what();
      report.exitCode = kExitFileError;
      std::cerr << "crossray check: " << path << ": error: " << e.what() << "\n";
      exitCode = std::max(exitCode, report.exitCode);
      reports.push_back(report);
      continue;
    }
    const bool failed = (stage1 && !report.stage1.pass) || (stage2 && !report.stage2.pass);
    report.exitCode = failed ? int(CompareStatus::Failure) : 0;
    exitCode = std::max(exitCode, report.exitCode);
    if (!json) {
      std::printf("crossray check: %s: %dx%d, shadows %s\n", path.c_str(), report.width, report.height,
                  shadows ? "on" : "off");
      if (stage1) printStage1(report);
      if (stage2) printStage2(report);
      std::printf("  %s\n", failed ? "FAILURE" : "PASS");
      std::fflush(stdout);
    }
    reports.push_back(report);
  }
  if (reportPath) {
    std::vector<ReportEntry> entries;
    for (const SceneReport& r : reports) entries.push_back(reportEntry(r));
    try {
      writeHtmlReport(*reportPath, "crossray check", std::move(entries));
    } catch (const std::exception& e) {
      std::cerr << "crossray check: file error: " << e.what() << "\n";
      return kExitFileError;
    }
    if (!json) std::printf("report: %s\n", reportPath->c_str());
  }
  if (json) {
    std::cout << "{\"status\": \"" << (exitCode == 0 ? "pass" : exitCode == kExitFileError ? "error" : "failure")
              << "\", \"exitCode\": " << exitCode << ", \"scenes\": [";
    for (std::size_t i = 0; i < reports.size(); ++i) std::cout << (i ? ", " : "") << sceneJson(reports[i]);
    std::cout << "]}\n";
  } else {
    std::printf("%s\n", exitCode == 0 ? "PASS" : exitCode == kExitFileError ? "ERROR" : "FAILURE");
  }
  return exitCode;
}

}  // namespace crossray::cli
