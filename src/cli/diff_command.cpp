// crossray diff A B: compares two images in linear HDR (docs/comparison.md), taking idiff's
// option spellings; --idiff-compatible gives idiff 2.4's verdict exactly. Exit codes are
// idiff's, not the rest of crossray's: 0 pass, 1 warning, 2 failure, 3 size or channel
// mismatch, 4 file error (a usage error is 1, as in idiff).
#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <sstream>
#include <string>

#include "cli/args.hpp"
#include "cli/commands.hpp"
#include "image/compare.hpp"
#include "image/image_io.hpp"
#include "math/errors.hpp"
#include "math/input_files.hpp"

namespace crossray::cli {

namespace {

constexpr int kExitFileError = 4;

double doubleValue(const Args& args, const std::string& name, double fallback) {
  const auto text = args.value(name);
  if (!text) return fallback;
  double v = 0.0;
  const auto [end, ec] = std::from_chars(text->data(), text->data() + text->size(), v);
  if (ec != std::errc() || end != text->data() + text->size() || !(v >= 0.0)) {
    throw UsageError("diff: --" + name + " must be a number >= 0 (inf allowed), got '" + *text +
                     "'");
  }
  return v;
}

std::vector<std::string> splitList(const std::string& text) {
  std::vector<std::string> items;
  std::istringstream in(text);
  std::string item;
  while (std::getline(in, item, ',')) {
    if (item.empty()) throw UsageError("diff: --channels has an empty name in '" + text + "'");
    items.push_back(item);
  }
  if (items.empty()) throw UsageError("diff: --channels needs at least one name");
  return items;
}

bool endsWith(std::string text, const std::string& suffix) {
  std::transform(text.begin(), text.end(), text.begin(),
                 [](unsigned char c) { return char(std::tolower(c)); });
  return text.size() >= suffix.size() &&
         text.compare(text.size() - suffix.size(), suffix.size(), suffix) == 0;
}

std::string location(const NonFinite& n, const char* image) {
  return std::to_string(n.count) + " NaN/Inf values in image " + image + ", the first at (" +
         std::to_string(n.x) + ", " + std::to_string(n.y) + ") channel " + n.channel;
}

std::string row(const ErrorStats& s) {
  char at[40], line[256];
  std::snprintf(at, sizeof at, "(%d, %d)", s.maxX, s.maxY);
  std::snprintf(line, sizeof line, "  %-12s %13s %13s %13s  %-12s %-8s %10s\n", s.channel.c_str(),
                formatNumber(s.meanAbs).c_str(), formatNumber(s.rms).c_str(),
                formatNumber(s.maxAbs).c_str(), at, s.maxChannel.c_str(),
                formatNumber(s.psnr).c_str());
  return line;
}

void printHuman(const CompareResult& r, const std::string& pathA, const std::string& pathB,
                int width, int height, const CompareOptions& o) {
  std::cout << "crossray diff: " << pathA << " vs " << pathB << ": " << width << "x" << height
            << ", " << r.channels.size() << " channels\n";
  for (const std::string& n : r.notes) std::cout << "  note: " << n << "\n";
  char line[256];
  std::snprintf(line, sizeof line, "  %-12s %13s %13s %13s  %-12s %-8s %10s\n", "channel",
                "mean abs", "RMS", "max abs", "at (x, y)", "in", "PSNR dB");
  std::cout << line;
  for (const ErrorStats& s : r.perChannel) std::cout << row(s);
  std::cout << row(r.overall);
  std::cout << "  fail: " << r.failPixels << " pixels (" << formatNumber(r.failPercent)
            << "%) over " << formatNumber(o.fail) << "; warn: " << r.warnPixels << " pixels ("
            << formatNumber(r.warnPercent) << "%) over " << formatNumber(o.warn) << "\n";
}

// A float as idiff's fmt "{}" prints it: the shortest decimal that reads back as the float.
std::string shortest(float v) {
  if (std::isnan(v)) return "nan";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  char text[32];
  const auto [end, ec] = std::to_chars(text, text + sizeof text, v);
  return std::string(text, ec == std::errc() ? end : text);
}

// printf-style "%g" with idiff's spelling of nan and inf.
std::string general(double v, const char* format = "%g") {
  if (std::isnan(v)) return "nan";
  if (std::isinf(v)) return "inf";
  char text[64];
  std::snprintf(text, sizeof text, format, v);
  return text;
}

// Values of every channel of `image` at data-window pixel (x, y), 0 outside its window.
std::string pixelValues(const Image& image, int x, int y) {
  std::string text;
  const int ix = x - image.originX(), iy = y - image.originY();
  const bool inside = ix >= 0 && iy >= 0 && ix < image.width() && iy < image.height();
  for (const ImageChannel& c : image.channels()) {
    const float v =
        inside ? c.values[std::size_t(iy) * std::size_t(image.width()) + std::size_t(ix)] : 0.0f;
    text += (text.empty() ? "" : ", ") + shortest(v);
  }
  return text;
}

// idiff's report lines (idiff.cpp, after the comparison), on stdout.
void printIdiffReport(const IdiffResult& r, const Image& a, const Image& b,
                      const CompareOptions& o) {
  std::cout << "  Mean error = " << general(r.meanError) << "\n";
  std::cout << "  RMS error = " << general(r.rmsError) << "\n";
  std::cout << "  Peak SNR = " << general(r.psnr) << "\n";
  std::cout << "  Max error  = " << general(r.maxError);
  if (r.maxError != 0.0) {
    const auto c = std::size_t(r.maxChannel);
    const std::string name = c < a.channels().size()   ? a.channels()[c].name
                             : c < b.channels().size() ? b.channels()[c].name
                                                       : "channel " + std::to_string(r.maxChannel);
    std::cout << " @ (" << r.maxX << ", " << r.maxY << ", " << name << ")  values are "
              << pixelValues(a, r.maxX, r.maxY) << " vs " << pixelValues(b, r.maxX, r.maxY);
  }
  std::cout << "\n";
  const double pixels = double(r.pixels);
  std::cout << "  " << r.warnPixels << " pixels ("
            << general(100.0 * double(r.warnPixels) / pixels, "%1.3g") << "%) over "
            << shortest(float(o.warn)) << "\n";
  std::cout << "  " << r.failPixels << " pixels ("
            << general(100.0 * double(r.failPixels) / pixels, "%1.3g") << "%) over "
            << shortest(float(o.fail)) << "\n";
}

const char* verdictWord(CompareStatus status) {
  return status == CompareStatus::Pass      ? "PASS"
         : status == CompareStatus::Warning ? "WARNING"
                                            : "FAILURE";
}

// Writes `image` to `path` (a .exr difference image); false, with the message, on failure.
bool writeDifference(const std::string& path, const Image& image) {
  try {
    writeImage(path, image);
    return true;
  } catch (const std::exception& e) {
    std::cerr << "crossray diff: file error: writing " << path << ": " << e.what() << "\n";
    return false;
  }
}

}  // namespace

int runDiff(int argc, char** argv) {
  Args args(
      "diff", "crossray diff A B [options]",
      "Compares image B against image A (OpenEXR, PNG, JPEG, HDR, TIFF, BMP or TGA) channel by\n"
      "channel in linear values: mean absolute error, RMS, maximum with its pixel, PSNR\n"
      "(peak 1.0), and the pixels over the fail and warn thresholds. Takes OpenImageIO idiff's\n"
      "option spellings (-fail, -warn, -q, -o, -abs, ...); --idiff-compatible gives idiff\n"
      "2.4's verdict exactly.\n\n"
      "The default verdict is crossray's own and differs from idiff's (docs/comparison.md):\n"
      "  - a NaN or Inf in either image is a failure (idiff 2.4: the first such pair only\n"
      "    sets the max error to inf, later NaNs are never counted, later infinities are),\n"
      "    except the same signed infinity at the same place in both (idiff: any infinity\n"
      "    matches any, +inf matches -inf, and NaN matches NaN);\n"
      "  - --failrelative/--warnrelative R divide by max(|A|, |B|) (idiff: by their mean);\n"
      "  - it fails only if more than --allowfailures pixels AND more than --failpercent %\n"
      "    fail, or over --hardfail; --hardfail and a warning still apply within\n"
      "    --allowfailures (idiff passes outright whenever at most -allowfailures pixels\n"
      "    fail, so it warns only when some pixel fails);\n"
      "  - data windows must agree and channels are matched by name (exit 3 otherwise; idiff\n"
      "    compares the union of the windows, black outside, and channels by position\n"
      "    (the percentages: of A's pixels, so over 100% with a larger B);\n"
      "  - |A - B| in double (idiff: in float), thresholds read as double (idiff: float;\n"
      "    negative ones are refused in both modes), PSNR with peak 1 (idiff: the largest\n"
      "    |value|, at least 1);\n"
      "  - -o writes |A - B| (idiff: A - B unless -abs), and .png gives a heat map (with\n"
      "    --idiff-compatible, .exr only); --json and --channels are crossray's only.\n\n"
      "Exit codes (idiff's, unlike the other crossray commands): 0 pass, 1 warning (or a\n"
      "usage error), 2 failure, 3 size or channel mismatch, 4 file error.",
      {
          {"fail", "X", "failure threshold on |A - B| (default 1e-6)"},
          {"failrelative", "R", "relative failure threshold (default 0: absolute only)"},
          {"failpercent", "P", "fail only if more than P% of the pixels fail (default 0)"},
          {"hardfail", "X", "fail if any |A - B| exceeds X (default inf)"},
          {"allowfailures", "N", "fail only if more than N pixels fail (default 0)"},
          {"warn", "X", "warning threshold on |A - B| (default 1e-6)"},
          {"warnrelative", "R", "relative warning threshold (default 0)"},
          {"warnpercent", "P", "warn only if more than P% of the pixels warn (default 0)"},
          {"hardwarn", "X", "warn if any |A - B| exceeds X (default inf)"},
          {"channels", "LIST",
           "channels or layers to compare, e.g. R,G,B or N (default: "
           "all of A's)"},
          {"output", "FILE",
           "diff.exr = |A - B| per channel, diff.png = heat map of the "
           "per-pixel max with a legend"},
          {"abs", "",
           "with --idiff-compatible, -o writes |A - B|, not A - B (the default\n"
           "mode always writes |A - B|)"},
          {"scale", "F", "multiply the .exr difference image by F (default 1)"},
          {"only-if-different", "",
           "write -o only if some value differs (max error not 0), as idiff's -od"},
          {"idiff-compatible", "",
           "OpenImageIO 2.4 idiff's verdict, exit codes and report, exactly (docs/comparison.md)"},
          {"json", "", "print the metrics as JSON on stdout instead of the table"},
          {"quiet", "", "print only the verdict line (errors still go to stderr)"},
          {"verbose", "",
           "with --idiff-compatible, print the report on a pass too (the default mode always "
           "does)"},
      });
  for (const char* name : {"fail", "failrelative", "failpercent", "hardfail", "allowfailures",
                           "warn", "warnrelative", "warnpercent", "hardwarn", "abs", "scale"}) {
    args.addAlias(std::string("-") + name, name);
  }
  args.addAlias("-od", "only-if-different");
  args.addAlias("-q", "quiet");
  args.addAlias("-v", "verbose");
  for (int i = 0; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "-p") {
      throw UsageError("diff: -p (idiff's perceptual comparison, Yee's metric) is not supported");
    }
    if (arg == "-a") {
      throw UsageError(
          "diff: -a (idiff: compare every subimage and MIP level) is not supported: "
          "diff reads the first subimage's first level");
    }
  }
  if (!args.parse(argc, argv)) return kExitSuccess;
  if (args.positionals().size() != 2) {
    throw UsageError("diff: expected two images A and B, got " +
                     std::to_string(args.positionals().size()) + " arguments");
  }
  CompareOptions options;
  options.fail = doubleValue(args, "fail", options.fail);
  options.failRelative = doubleValue(args, "failrelative", options.failRelative);
  options.failPercent = doubleValue(args, "failpercent", options.failPercent);
  options.hardFail = doubleValue(args, "hardfail", options.hardFail);
  options.warn = doubleValue(args, "warn", options.warn);
  options.warnRelative = doubleValue(args, "warnrelative", options.warnRelative);
  options.warnPercent = doubleValue(args, "warnpercent", options.warnPercent);
  options.hardWarn = doubleValue(args, "hardwarn", options.hardWarn);
  options.allowFailures = args.uint64Value("allowfailures").value_or(0);
  if (const auto list = args.value("channels")) options.channels = splitList(*list);
  const bool idiff = args.has("idiff-compatible");
  const auto output = args.value("output");
  if (output && !endsWith(*output, ".exr") && (idiff || !endsWith(*output, ".png"))) {
    throw UsageError(idiff ? "diff: with --idiff-compatible, -o must name a .exr file (the "
                             "difference values), got '" +
                                 *output + "'"
                           : "diff: -o must name a .exr (difference) or .png (heat map) file, "
                             "got '" +
                                 *output + "'");
  }
  float scale = 1.0f;
  if (const auto text = args.value("scale")) {
    const auto [end, ec] = std::from_chars(text->data(), text->data() + text->size(), scale);
    if (ec != std::errc() || end != text->data() + text->size() || !std::isfinite(scale)) {
      throw UsageError("diff: --scale must be a finite number, got '" + *text + "'");
    }
    if (output && endsWith(*output, ".png")) {
      throw UsageError(
          "diff: --scale applies to a .exr difference image (the heat map scales "
          "itself to the largest difference)");
    }
  }
  const bool json = args.has("json"), quiet = args.has("quiet");
  if (idiff && (json || !options.channels.empty())) {
    throw UsageError(std::string("diff: --idiff-compatible compares every channel by position "
                                 "and prints idiff's report: it takes no ") +
                     (json ? "--json" : "--channels"));
  }
  const bool onlyIfDifferent = args.has("only-if-different");
  const std::string pathA = args.positionals()[0], pathB = args.positionals()[1];

  Image a, b;
  try {
    if (output) {
      validateOutputPath(*output);
      for (const std::string& input : {pathA, pathB}) {
        if (sameFile(*output, input)) {
          throw InputError("-o " + *output + " is the input " + input +
                           " (by device and inode): refusing to overwrite an input");
        }
      }
    }
    a = readImage(pathA);
    b = readImage(pathB);
  } catch (const InputError& e) {
    std::cerr << "crossray diff: file error: " << e.what() << "\n";
    return kExitFileError;
  }

  if (idiff) {
    if (!quiet) std::cout << "Comparing \"" << pathA << "\" and \"" << pathB << "\"\n";
    const IdiffResult r = compareImagesIdiff(a, b, options);
    if (args.has("verbose") || (r.status != CompareStatus::Pass && !quiet)) {
      printIdiffReport(r, a, b, options);
    }
    if (output && (r.maxError != 0.0 || !onlyIfDifferent) &&
        !writeDifference(*output, idiffDifferenceImage(a, b, args.has("abs"), scale))) {
      return kExitFileError;
    }
    // idiff -q prints only a failure, on stderr.
    if (!quiet) {
      std::cout << verdictWord(r.status) << "\n";
    } else if (r.status == CompareStatus::Failure) {
      std::cerr << "FAILURE\n";
    }
    return int(r.status);
  }

  const CompareResult r = compareImages(a, b, options);
  if (json) std::cout << compareJson(r, pathA, pathB);
  if (r.status == CompareStatus::Mismatch) {
    std::cerr << "crossray diff: mismatch: " << r.mismatch << "\n";
    if (!json) std::cout << "MISMATCH: " << r.mismatch << "\n";
    return int(r.status);
  }
  if (!json && !quiet) printHuman(r, pathA, pathB, a.width(), a.height(), options);
  for (const auto& [n, name] : {std::pair{&r.nonFiniteA, "A"}, std::pair{&r.nonFiniteB, "B"}}) {
    if (n->count > 0) std::cerr << "crossray diff: failure: " << location(*n, name) << "\n";
  }

  const bool differs = r.overall.maxAbs != 0.0 || r.nonFiniteA.count > 0 || r.nonFiniteB.count > 0;
  if (output && (differs || !onlyIfDifferent)) {
    if (endsWith(*output, ".exr")) {
      if (!writeDifference(*output, differenceImage(a, b, r.channels, scale))) {
        return kExitFileError;
      }
    } else {
      try {
        const Image map = heatMapImage(a, b, r.channels, r.overall.maxAbs);
        WriteOptions write;
        write.view = "Raw";  // the heat map's colours are display values already
        try {
          writeImage(*output, map, write);
        } catch (const InputError&) {
          // A $OCIO config without a Raw view: the default view still shows the map.
          std::cerr << "crossray diff: note: the OCIO config has no 'Raw' view; the heat map "
                       "goes through the default view\n";
          write.view.clear();
          writeImage(*output, map, write);
        }
      } catch (const std::exception& e) {
        std::cerr << "crossray diff: file error: writing " << *output << ": " << e.what() << "\n";
        return kExitFileError;
      }
    }
  }

  if (!json) std::cout << verdictWord(r.status) << "\n";
  return int(r.status);
}

}  // namespace crossray::cli
