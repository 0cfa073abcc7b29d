// crossray check SCENE...: the arguments, the table, the JSON, the kept images and the report
// of the cross-validation check/check_scene.hpp runs on each scene (docs/comparison.md,
// "crossray check"). Exit codes as diff's (idiff's): 0 pass, 1 warning or usage error,
// 2 failure, 3 mismatch, 4 file error (a scene that cannot be read or is not valid, or an
// output that cannot be written).
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>

#include "accel/embree_isa.hpp"
#include "check/check_scene.hpp"
#include "cli/args.hpp"
#include "cli/commands.hpp"
#include "cli/modules.hpp"
#include "cli/render_output.hpp"
#include "cli/scene_options.hpp"
#include "image/compare.hpp"
#include "image/html_report.hpp"
#include "image/image_io.hpp"
#include "math/errors.hpp"
#include "math/libm_variant.hpp"
#include "scene/scene_loader.hpp"
#include "version.hpp"

namespace crossray::cli {

namespace {

constexpr int kExitFileError = 4;

std::vector<int> parseLevels(const std::string& text) {
  std::vector<int> levels;
  std::istringstream in(text);
  std::string item;
  while (std::getline(in, item, ',')) {
    char* end = nullptr;
    const long v = std::strtol(item.c_str(), &end, 10);
    if (item.empty() || *end != '\0' || v < 1 || v > 256) {
      throw UsageError("check: --levels needs integers in [1, 256], got '" + item + "' in '" +
                       text + "'");
    }
    if (!levels.empty() && v <= levels.back()) {
      throw UsageError("check: --levels must increase, got '" + text + "'");
    }
    levels.push_back(int(v));
  }
  // Each curved object needs kStage2MinJudgedSteps steps between levels.
  if (int(levels.size()) < kStage2MinJudgedSteps + 1) {
    throw UsageError("check: --levels needs at least " + std::to_string(kStage2MinJudgedSteps + 1) +
                     " levels (stage 2 judges " + std::to_string(kStage2MinJudgedSteps) +
                     " steps per curved object), got '" + text + "'");
  }
  return levels;
}

struct SceneReport {
  std::string path;
  bool loaded = false;
  std::string error;
  int width = 0, height = 0;
  bool shadows = false;
  bool runStage1 = false, runStage2 = false;
  CheckResult check;
  int exitCode = 0;
  std::vector<ReportImage> images;  // for --report
};

Image heatMap(const Image& trace, const Image& raster,
              HeatMapScale mapping = HeatMapScale::Linear) {
  const std::vector<std::string> rgb = {"R", "G", "B"};
  if (mapping == HeatMapScale::Log) return heatMapImage(trace, raster, rgb, 1.0, mapping);
  const CompareResult c = compareImages(trace, raster, CompareOptions{rgb});
  return heatMapImage(trace, raster, rgb, c.overall.maxAbs);
}

// Keeps the images of one comparison: in the -o folder (EXRs and the heat map) and for the
// report (stage 1's and stage 2's finest trace and raster as one view, each level's heat maps,
// linear and log, as views a click steps through the levels of).
void keepImages(const std::optional<std::filesystem::path>& dir,
                std::optional<ExrCompression> compression, bool forReport, bool finest,
                const std::string& stem, const std::string& caption, const std::string& view,
                const Image& trace, const Image& raster, SceneReport& report) {
  if (!dir && !forReport) return;
  const Image heat = heatMap(trace, raster);
  if (dir) {
    WriteOptions exr;
    exr.compression = compression;
    writeImage((*dir / (stem + "-trace.exr")).string(), trace, exr);
    writeImage((*dir / (stem + "-raster.exr")).string(), raster, exr);
    WriteOptions write;
    write.view = "Raw";  // the heat map's colours are display values already
    writeImage((*dir / (stem + "-heat.png")).string(), heat, write);
  }
  if (!forReport) return;
  std::vector<ReportImage>& images = report.images;
  if (finest) {
    images.push_back({"trace, " + caption, trace, false, "", view});
    images.push_back({"raster, " + caption, raster, false, "", view});
  }
  images.push_back({"|trace - raster| (max channel), " + caption, heat, true, "", view + " heat"});
  images.push_back({"|trace - raster|, log scale 1e-6 to 1, " + caption,
                    heatMap(trace, raster, HeatMapScale::Log), true, "", view + " log heat"});
}

// The kept images hold the object ids beside the beauty layer.
const std::vector<Aov> kAovs = {Aov::ObjectId};

// Keeps the compared frames: every frame in the -o folder and for the report.
void keepFrames(const CheckFrames& f, const std::optional<std::filesystem::path>& dir,
                std::optional<ExrCompression> compression,
                const std::optional<std::string>& reportPath, const CheckOptions& options,
                const std::string& stem, SceneReport& report) {
  const bool forReport = reportPath.has_value();
  if (!dir && !forReport) return;
  const std::string level = std::to_string(f.level);
  const std::string series = f.textured ? "stage2-textured" : "stage2";
  const std::string name = f.textured ? "stage 2 textured" : "stage 2";
  keepImages(dir, compression, forReport, f.stage == 1 || f.level == options.levels.back(),
             f.stage == 1 ? stem + "-stage1" : stem + "-" + series + "-level" + level,
             f.stage == 1 ? "stage 1" : name + " level " + level, f.stage == 1 ? "stage 1" : name,
             toImage(f.trace, kAovs), toImage(f.raster, kAovs), report);
}

void printStage1(const SceneReport& s) {
  const Stage1Result& r = s.check.stage1;
  std::printf("  stage 1 (pipeline agreement, tessellation %s%d, %zu triangles): %s\n", "level ",
              s.check.stage1Level, r.triangles, r.pass ? "PASS" : "FAILURE");
  std::printf("    mean abs off silhouettes %s = %s of the image mean %s (limit %s)%s\n",
              formatNumber(r.meanAbs).c_str(), formatNumber(r.meanRelative).c_str(),
              formatNumber(r.imageMean).c_str(), formatNumber(kStage1MeanRelative).c_str(),
              r.meanOk ? "" : "  <- over");
  std::printf(
      "    (every pixel: mean abs %s = %s of the mean; %llu of %llu silhouette pixels over %s)\n",
      formatNumber(r.meanAbsAll).c_str(), formatNumber(r.meanRelativeAll).c_str(),
      static_cast<unsigned long long>(r.silhouetteOver),
      static_cast<unsigned long long>(r.silhouettePixels),
      formatNumber(kStage1PixelTolerance).c_str());
  std::printf(
      "    %llu of %llu pixels off silhouettes (%s%%) within %s (limit %s%%)%s; max abs %s at (%d, "
      "%d)\n",
      static_cast<unsigned long long>(r.withinPixels),
      static_cast<unsigned long long>(r.interiorPixels), formatNumber(r.withinPercent).c_str(),
      formatNumber(kStage1PixelTolerance).c_str(), formatNumber(kStage1WithinPercent).c_str(),
      r.pixelsOk ? "" : "  <- under", formatNumber(r.interiorMaxAbs).c_str(), r.maxX, r.maxY);
  if (r.textured) {
    std::printf("    (textured: differences counted beyond %s x each channel's local detail)\n",
                formatNumber(kTextureDetail).c_str());
  }
  if (r.shadows) {
    std::printf(
        "    (shadows: %llu pixels near shadow edges allowed the light the edge takes away, "
        "within up to %d pixels)\n",
        static_cast<unsigned long long>(r.shadowEdgePixels), r.maxShadowRadius);
  }
  if (r.nonFinite)
    std::printf("    %llu pixels NaN or Inf\n", static_cast<unsigned long long>(r.nonFinite));
}

// An object's step ratios, finest last; a step not judged (from the floor) is marked *.
std::string objectRatios(const Stage2Object& o) {
  std::string ratios;
  for (std::size_t i = 1; i < o.levels.size(); ++i) {
    if (i > 1) ratios += ' ';
    ratios += formatNumber(o.levels[i].ratio, 3);
    if (!o.levels[i].judged) ratios += '*';
  }
  return ratios;
}

std::string objectVerdict(const Stage2Object& o, const std::string& passed) {
  if (o.verdict == Stage2Verdict::Pass) return passed;
  return std::string(o.verdict == Stage2Verdict::NotJudged ? "not judged: " : "") + o.reason;
}

// Stage 2's word for the table: PASS, FAILURE or NOT JUDGED (not a pass).
const char* stage2Word(const Stage2Result& r) {
  return r.verdict == Stage2Verdict::Pass      ? "PASS"
         : r.verdict == Stage2Verdict::Failure ? "FAILURE"
                                               : "NOT JUDGED";
}

// Stage 2's two series: the untextured curved objects at one sample per pixel and the textured
// ones supersampled.
void printStage2(const Stage2Result& r, bool textured) {
  const char* kind = textured ? "textured" : "untextured";
  if (r.skipped) {
    std::printf("  stage 2 (analytic agreement, %s): skipped, no %s curved analytic shape\n", kind,
                kind);
    return;
  }
  const std::string samples = std::to_string(r.supersampling) + " x " +
                              std::to_string(r.supersampling) + " samples per pixel";
  std::printf(
      "  stage 2 (analytic agreement, %s, %s: every step falls >= %sx, the finest >= %sx, while "
      "the error is over %s: %s of the image mean %s or %sx %s mean difference %s there): %s\n",
      kind, samples.c_str(), formatNumber(kStage2MinFall).c_str(),
      formatNumber(kStage2MinRatio).c_str(), formatNumber(r.floor).c_str(),
      formatNumber(kStage2Floor).c_str(), formatNumber(r.imageMean).c_str(),
      formatNumber(textured ? kStage2TexturedMargin : kStage2Stage1Margin).c_str(),
      textured ? "the finest level's" : "stage 1's", formatNumber(r.filterDifference).c_str(),
      stage2Word(r));
  std::printf("    %6s %10s %9s %13s %13s %8s\n", "level", "triangles", "pixels", "mean abs",
              "max abs", "ratio");
  for (const Stage2Level& row : r.levels) {
    std::printf("    %6d %10zu %9llu %13s %13s %8s%s\n", row.level, row.triangles,
                static_cast<unsigned long long>(row.pixels), formatNumber(row.meanAbs).c_str(),
                formatNumber(row.maxAbs).c_str(),
                row.ratio > 0.0 ? formatNumber(row.ratio, 4).c_str() : "-",
                !row.judged ? (row.ratio > 0.0 ? "  (at the floor)" : "")
                            : (row.pass ? "" : "  <- too slow"));
  }
  std::printf(
      "    each object (%d judged steps that pass, if it has >= %llu pixels at every level):\n",
      kStage2MinJudgedSteps, static_cast<unsigned long long>(kStage2MinObjectPixels));
  std::printf("    %4s %-20s %9s %7s %s\n", "id", "object", "pixels", "judged", "ratios");
  for (const Stage2Object& o : r.objects) {
    const std::string verdict = objectVerdict(o, "");
    std::printf("    %4u %-20s %9llu %7d %s%s%s\n", o.id, o.name.c_str(),
                static_cast<unsigned long long>(o.fewestPixels), o.judgedSteps,
                objectRatios(o).c_str(), verdict.empty() ? "" : "  <- ", verdict.c_str());
  }
  if (r.objects.size() > 0) std::printf("    (* at the floor: not judged)\n");
  std::printf("    %d of %zu objects judged\n", r.judgedObjects, r.objects.size());
  if (!r.judgedAnObject)
    std::printf(
        "    no curved object covers %llu pixels: nothing to judge (a larger image helps)\n",
        static_cast<unsigned long long>(kStage2MinObjectPixels));
  if (r.nonFinite)
    std::printf("    %llu pixels NaN or Inf\n", static_cast<unsigned long long>(r.nonFinite));
}

// Stage 2's rows (the pooled ones with the triangles drawn; an object's rows share them).
nlohmann::ordered_json stage2RowsJson(const std::vector<Stage2Level>& levels, bool triangles) {
  nlohmann::ordered_json rows = nlohmann::ordered_json::array();
  for (std::size_t i = 0; i < levels.size(); ++i) {
    const Stage2Level& row = levels[i];
    nlohmann::ordered_json o = {{"level", row.level}};
    if (triangles) o["triangles"] = row.triangles;
    o["pixels"] = row.pixels;
    o["meanAbsError"] = row.meanAbs;
    o["maxAbsError"] = row.maxAbs;
    o["ratio"] = i ? nlohmann::ordered_json(row.ratio) : nlohmann::ordered_json();
    o["judged"] = row.judged;
    o["pass"] = row.pass;
    rows.push_back(std::move(o));
  }
  return rows;
}

// One stage 2 series as JSON.
nlohmann::ordered_json stage2Json(const Stage2Result& r) {
  nlohmann::ordered_json objects = nlohmann::ordered_json::array();
  for (const Stage2Object& object : r.objects) {
    objects.push_back({{"id", object.id},
                       {"name", object.name},
                       {"fewestPixels", object.fewestPixels},
                       {"judgeable", object.judgeable},
                       {"judgedSteps", object.judgedSteps},
                       {"pass", object.verdict == Stage2Verdict::Pass},
                       {"verdict", stage2VerdictName(object.verdict)},
                       {"reason", object.reason},
                       {"levels", stage2RowsJson(object.levels, false)}});
  }
  return {{"pass", r.pass},
          {"verdict", r.skipped ? "skipped" : stage2VerdictName(r.verdict)},
          {"skipped", r.skipped},
          {"imageMean", r.imageMean},
          {"minRatio", kStage2MinRatio},
          {"minFall", kStage2MinFall},
          {"floor", r.floor},
          {"floorRelative", kStage2Floor},
          {"nonFinite", r.nonFinite},
          {"levels", stage2RowsJson(r.levels, true)},
          {"minJudgedSteps", kStage2MinJudgedSteps},
          {"minObjectPixels", kStage2MinObjectPixels},
          {"judgedAnObject", r.judgedAnObject},
          {"judgedObjects", r.judgedObjects},
          {"notJudgedObjects", r.notJudgedObjects},
          {"objects", std::move(objects)}};
}

// Numbers go in as doubles: nlohmann-json writes the shortest decimal that reads back as the
// same double, and NaN or an infinity as null.
nlohmann::ordered_json sceneJson(const SceneReport& s) {
  nlohmann::ordered_json o = {{"scene", s.path}};
  if (!s.loaded) {
    o["error"] = s.error;
    o["exitCode"] = s.exitCode;
    return o;
  }
  o["width"] = s.width;
  o["height"] = s.height;
  o["shadows"] = s.shadows;
  if (s.runStage1) {
    const Stage1Result& r = s.check.stage1;
    o["stage1"] = {{"pass", r.pass},
                   {"level", s.check.stage1Level},
                   {"triangles", r.triangles},
                   {"imageMean", r.imageMean},
                   {"meanAbsError", r.meanAbs},
                   {"meanRelative", r.meanRelative},
                   {"meanAbsErrorAllPixels", r.meanAbsAll},
                   {"meanRelativeAllPixels", r.meanRelativeAll},
                   {"silhouettePixelsOver", r.silhouetteOver},
                   {"meanRelativeLimit", kStage1MeanRelative},
                   {"pixels", r.pixels},
                   {"silhouettePixels", r.silhouettePixels},
                   {"interiorPixels", r.interiorPixels},
                   {"withinPixels", r.withinPixels},
                   {"withinPercent", r.withinPercent},
                   {"pixelTolerance", kStage1PixelTolerance},
                   {"withinPercentLimit", kStage1WithinPercent},
                   {"interiorMaxAbsError", r.interiorMaxAbs},
                   {"maxX", r.maxX},
                   {"maxY", r.maxY},
                   {"textured", r.textured},
                   {"textureDetailAllowance", r.textured ? kTextureDetail : 0.0},
                   {"shadowEdgePixels", r.shadowEdgePixels},
                   {"maxShadowEdgeRadius", r.maxShadowRadius},
                   {"nonFinite", r.nonFinite}};
  }
  if (s.runStage2) {
    o["stage2"] = stage2Json(s.check.stage2);
    // The textured series: the same fields, at its samples per pixel.
    nlohmann::ordered_json textured = stage2Json(s.check.stage2Textured);
    textured["supersampling"] = s.check.stage2Textured.supersampling;
    textured["filterDifference"] = s.check.stage2Textured.filterDifference;
    o["stage2"]["textured"] = std::move(textured);
  }
  o["exitCode"] = s.exitCode;
  return o;
}

// The report's entry for a scene. Severity: the worst criterion's value over its limit (1 at
// the limit, larger when worse).
ReportEntry reportEntry(const SceneReport& s) {
  ReportEntry e;
  e.title = s.path;
  e.images = s.images;
  if (!s.loaded || !s.error.empty()) {
    e.status = ReportStatus::Error;
    e.message = s.error;
    return e;
  }
  e.status = s.exitCode == 0                             ? ReportStatus::Pass
             : s.exitCode == int(CompareStatus::Warning) ? ReportStatus::Warning
                                                         : ReportStatus::Failure;
  e.metrics.push_back({"size", std::to_string(s.width) + " x " + std::to_string(s.height), false});
  e.metrics.push_back({"shadows", s.shadows ? "on" : "off", false});
  if (s.runStage1) {
    const Stage1Result& r = s.check.stage1;
    e.metrics.push_back({"stage 1",
                         std::string(r.pass ? "pass" : "FAILURE") + " (level " +
                             std::to_string(s.check.stage1Level) + ", " +
                             std::to_string(r.triangles) + " triangles)",
                         !r.pass});
    e.metrics.push_back({"mean abs / image mean (limit " + formatNumber(kStage1MeanRelative) + ")",
                         formatNumber(r.meanRelative), !r.meanOk});
    e.metrics.push_back({"% off silhouettes within " + formatNumber(kStage1PixelTolerance) +
                             " (limit " + formatNumber(kStage1WithinPercent) + ")",
                         formatNumber(r.withinPercent), !r.pixelsOk});
    e.metrics.push_back({"max abs off silhouettes",
                         formatNumber(r.interiorMaxAbs) + " at (" + std::to_string(r.maxX) + ", " +
                             std::to_string(r.maxY) + ")",
                         false});
    if (r.nonFinite) e.metrics.push_back({"NaN or Inf pixels", std::to_string(r.nonFinite), true});
    e.severity = std::max({e.severity, r.meanRelative / kStage1MeanRelative,
                           (100.0 - r.withinPercent) / (100.0 - kStage1WithinPercent)});
  }
  for (const bool textured : {false, true}) {
    if (!s.runStage2) break;
    const Stage2Result& r = textured ? s.check.stage2Textured : s.check.stage2;
    const std::string kind = textured ? "textured" : "untextured";
    const std::string name = textured ? "stage 2 textured" : "stage 2";
    e.metrics.push_back({name,
                         r.skipped ? "skipped (no " + kind + " curved analytic shape)"
                                   : (r.pass ? "pass" : stage2Word(r)),
                         !r.pass});
    if (!r.skipped) {
      ReportTable t{name + ": analytic shapes against the tessellation (" +
                        std::to_string(r.supersampling) + " x " + std::to_string(r.supersampling) +
                        " samples per pixel)",
                    {"level", "triangles", "pixels", "mean abs", "max abs", "ratio", ""},
                    {}};
      for (const Stage2Level& row : r.levels) {
        t.rows.push_back({std::to_string(row.level), std::to_string(row.triangles),
                          std::to_string(row.pixels), formatNumber(row.meanAbs),
                          formatNumber(row.maxAbs),
                          row.ratio > 0.0 ? formatNumber(row.ratio, 4) : "-",
                          !row.judged ? (row.ratio > 0.0 ? "at the floor" : "")
                                      : (row.pass ? "ok" : "too slow")});
        if (row.judged && row.ratio > 0.0)
          e.severity = std::max(e.severity, kStage2MinFall / row.ratio);
      }
      e.tables.push_back(std::move(t));
      ReportTable objects{name + " per object (at least " + std::to_string(kStage2MinJudgedSteps) +
                              " judged steps each)",
                          {"id", "object", "pixels", "judged steps", "ratios", ""},
                          {}};
      for (const Stage2Object& o : r.objects) {
        objects.rows.push_back({std::to_string(o.id), o.name, std::to_string(o.fewestPixels),
                                std::to_string(o.judgedSteps), objectRatios(o),
                                objectVerdict(o, "ok")});
      }
      e.tables.push_back(std::move(objects));
    }
  }
  return e;
}

}  // namespace

int runCheck(int argc, char** argv) {
  Args args(
      "check", "crossray check SCENE.yaml... [options]",
      "Renders each scene through the ray tracer and the rasterizer in comparison mode\n"
      "(max depth 0, or 1 when every mirror is planar and nothing is transmissive;\n"
      "1 sample at pixel centres; shadows on unless --shadows off) and\n"
      "compares them. Stage 1 (pipeline agreement): the tracer traces the very\n"
      "tessellation the rasterizer draws; the mean absolute error must be below 1e-4 of\n"
      "the image's mean and 99.5% of the pixels off silhouettes within 1e-3. Stage 2\n"
      "(analytic agreement): the exact shapes against the rasterizer's tessellation at\n"
      "increasing levels; the error on curved shapes must fall at the second-order\n"
      "rate, over all of them and on each curved object (at least 2 judged steps);\n"
      "an object under 64 compared pixels is not judged, which is not a pass. Textured\n"
      "curved shapes are judged in a second series at 4 x 4 samples per pixel in both.\n"
      "See docs/comparison.md.\n\n"
      "Exit codes (diff's): 0 pass, 1 warning: stage 2 not judged (or a usage error),\n"
      "2 failure, 3 mismatch, 4 file error (a scene that cannot be read or is invalid,\n"
      "an unwritable -o).",
      {
          {"stage", "1|2|all", "which stages to run (default all)"},
          {"tessellation", "N",
           "stage 1: tessellation level of every analytic shape "
           "(default: the scene's levels)"},
          {"levels", "LIST", "stage 2: increasing levels (default 4,8,16,32,64)"},
          {"width", "N",
           "override the film width (check at reduced size); alone, the height keeps "
           "each scene's aspect ratio (rounded, halves up)"},
          {"height", "N", "override the film height; alone, the width keeps the aspect ratio"},
          {"shadows", "on|off",
           "stage 1's shadow setting of both pipelines (default on: it allows the filtered "
           "shadow maps' penumbra at shadow edges, derived from the map size); stage 2 "
           "compares without shadows"},
          {"shadow-map-size", "N", "raster shadow-map side with shadows on (default 2048)"},
          {"threads", "N",
           "threads of both pipelines (default 0: every hardware thread); the images do "
           "not change"},
          {"output", "DIR", "keep the images and heat maps in this folder"},
          compressionOption(),
          {"json", "", "print the results as JSON on stdout instead of the table"},
          {"report", "FILE.html",
           "write an HTML page (its images in FILE-files/): the run's metadata, per scene "
           "the trace and raster images, the heat maps of stage 1 and of each stage 2 level, "
           "the metrics, worst first"},
      },
      sceneOptions());
  if (!args.parse(argc, argv)) return kExitSuccess;
  if (args.positionals().empty()) throw UsageError("check: expected at least one scene file");
  const std::string stage = args.value("stage").value_or("all");
  if (stage != "1" && stage != "2" && stage != "all") {
    throw UsageError("check: --stage must be 1, 2 or all, got '" + stage + "'");
  }
  const bool stage1 = stage != "2", stage2 = stage != "1";
  const auto tessellation = args.intValue("tessellation", 1, 256);
  const std::vector<int> levels = parseLevels(args.value("levels").value_or("4,8,16,32,64"));
  const FilmSizeRequest filmSize = args.filmSize();
  const int threads = args.threads();
  const auto shadowMapSize = args.intValue("shadow-map-size", 1, 65536);
  bool shadows = true;
  if (const auto s = args.value("shadows")) {
    if (*s != "on" && *s != "off")
      throw UsageError("check: --shadows must be on or off, got '" + *s + "'");
    shadows = *s == "on";
  }
  const bool json = args.has("json");
  const std::optional<ExrCompression> compression =
      parseCompression("check", args.value("compression"));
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
      std::cerr << "crossray check: file error: --report " << *reportPath << ": the folder "
                << folder.string() << " does not exist\n";
      return kExitFileError;
    }
  }

  CheckOptions options;
  options.stage1 = stage1;
  options.stage2 = stage2;
  options.tessellation = tessellation;
  options.levels = levels;
  options.shadows = shadows;
  options.trace.threads = threads;
  options.trace.embreeIsaConfig = embreeIsaConfigFromEnvironment();
  options.raster.threads = threads;
  options.raster.shadowMapSize = shadowMapSize.value_or(2048);

  std::vector<SceneRequest> requests;  // every scene's options checked before any load
  for (const std::string& path : args.positionals())
    requests.push_back(sceneRequest("check", args, path));

  std::vector<SceneReport> reports;
  int exitCode = 0;
  for (const SceneRequest& request : requests) {
    const std::string& path = request.path;
    SceneReport report;
    report.path = path;
    report.runStage1 = stage1;
    report.runStage2 = stage2;
    SceneDesc scene;
    try {
      scene = loadRequestedScene(request);
      if (const auto size = filmSize.over(scene.film.width, scene.film.height))
        resizeFilm(scene, size->width, size->height);
    } catch (const InputError& e) {
      report.error = e.what();
      report.exitCode = kExitFileError;
      std::cerr << "crossray check: file error: " << e.what() << "\n";
      exitCode = std::max(exitCode, report.exitCode);
      reports.push_back(report);
      continue;
    }
    report.loaded = true;
    report.width = scene.film.width;
    report.height = scene.film.height;
    report.shadows = shadows;
    const std::string stem = std::filesystem::path(path).stem().string();
    options.onFrames = [&](const CheckFrames& f) {
      keepFrames(f, outDir, compression, reportPath, options, stem, report);
    };
    try {
      report.check = rasterModule().checkScene(scene, options);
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
    const bool failed = !report.check.pass;
    // A stage 2 that judged too little is not a pass but no failure either: diff's warning.
    const Stage2Verdict plain = report.check.stage2.verdict;
    const Stage2Verdict textured = report.check.stage2Textured.verdict;
    const bool notJudged =
        stage2 && plain != Stage2Verdict::Failure && textured != Stage2Verdict::Failure &&
        (plain == Stage2Verdict::NotJudged || textured == Stage2Verdict::NotJudged) &&
        (!stage1 || report.check.stage1.pass);
    report.exitCode = !failed     ? 0
                      : notJudged ? int(CompareStatus::Warning)
                                  : int(CompareStatus::Failure);
    exitCode = std::max(exitCode, report.exitCode);
    if (!json) {
      std::printf("crossray check: %s: %dx%d, shadows %s\n", path.c_str(), report.width,
                  report.height, shadows ? "on" : "off");
      if (stage1) printStage1(report);
      if (stage2) {
        printStage2(report.check.stage2, false);
        printStage2(report.check.stage2Textured, true);
      }
      std::printf("  %s\n", !failed ? "PASS" : notJudged ? "NOT JUDGED" : "FAILURE");
      std::fflush(stdout);
    }
    reports.push_back(report);
  }
  if (reportPath) {
    std::vector<ReportEntry> entries;
    for (const SceneReport& r : reports) entries.push_back(reportEntry(r));
    try {
      std::vector<ReportField> metadata =
          reportRunMetadata(kGitCommit, commandLine("check", argc, argv));
      metadata.push_back(
          {"threads used",
           std::to_string(threads ? unsigned(threads) : std::thread::hardware_concurrency())});
      metadata.push_back({"Embree ISA", effectiveEmbreeIsa(options.trace.embreeIsaConfig)});
      metadata.push_back({"libm", libmVariant()});
      writeHtmlReport(*reportPath, "crossray check", metadata, std::move(entries));
    } catch (const std::exception& e) {
      std::cerr << "crossray check: file error: " << e.what() << "\n";
      return kExitFileError;
    }
    if (!json) std::printf("report: %s\n", reportPath->c_str());
  }
  if (json) {
    nlohmann::ordered_json out = {
        {"status", exitCode == 0                             ? "pass"
                   : exitCode == kExitFileError              ? "error"
                   : exitCode == int(CompareStatus::Warning) ? "not judged"
                                                             : "failure"},
        {"exitCode", exitCode},
        {"scenes", nlohmann::ordered_json::array()}};
    for (const SceneReport& r : reports) out["scenes"].push_back(sceneJson(r));
    // A path that is not UTF-8 gets U+FFFD for its invalid bytes: JSON text is UTF-8.
    std::cout << out.dump(-1, ' ', false, nlohmann::ordered_json::error_handler_t::replace) << "\n";
  } else {
    std::printf("%s\n", exitCode == 0                             ? "PASS"
                        : exitCode == kExitFileError              ? "ERROR"
                        : exitCode == int(CompareStatus::Warning) ? "NOT JUDGED"
                                                                  : "FAILURE");
  }
  return exitCode;
}

}  // namespace crossray::cli
