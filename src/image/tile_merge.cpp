#include "image/tile_merge.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>

#include "image/image_io.hpp"
#include "math/errors.hpp"

namespace crossray {
namespace {

// The attributes that describe one render rather than the image: each tile has its own.
constexpr const char* kCommandLine = "crossray:commandLine";
constexpr const char* kRenderTime = "crossray:renderTime";
constexpr const char* kNonFiniteSamples = "crossray:nonFiniteSamples";
constexpr const char* kDateTime = "DateTime";

bool perTile(const std::string& name) {
  return name == kCommandLine || name == kRenderTime || name == kNonFiniteSamples ||
         name == kDateTime;
}

// Cryptomatte's header (image/cryptomatte.hpp): the same in every tile of a render.
bool cryptomatte(const std::string& name) { return name.rfind("cryptomatte/", 0) == 0; }

// What every crossray render records (cli/render_output.hpp): without these a file is not one.
constexpr const char* kRequired[] = {
    "crossray:sceneSha256", "crossray:inputsSha256", "crossray:resolution", "crossray:seed",
    "crossray:samples",     "crossray:pipeline",     "crossray:gitCommit",  kCommandLine};

// An attribute's place in kRequired, past its end for the others.
std::size_t requiredRank(const std::string& name) {
  return std::size_t(std::find(std::begin(kRequired), std::end(kRequired), name) -
                     std::begin(kRequired));
}

// The attributes the EXR reader reports that encodeExr writes itself (exr_file.hpp), with the
// values it writes; the reader's own (oiio:*) with the values it gives a one-part file. A
// tile with another value is not a file crossray wrote.
struct FixedAttribute {
  const char* name;
  AttributeValue value;
};
const std::vector<FixedAttribute>& fixedAttributes() {
  static const std::vector<FixedAttribute> fixed = {
      {"PixelAspectRatio", 1.0f},
      {"screenWindowCenter", std::string("0, 0")},
      {"screenWindowWidth", 1.0f},
      {"chromaticities", std::string("0.64, 0.33, 0.3, 0.6, 0.15, 0.06, 0.3127, 0.329")},
      {"oiio:ColorSpace", std::string("Linear")},
      {"oiio:subimages", 1},
  };
  return fixed;
}

bool sameValue(const AttributeValue& a, const AttributeValue& b) {
  if (a.index() != b.index()) return false;
  if (const auto* f = std::get_if<float>(&a)) {
    return std::memcmp(f, &std::get<float>(b), sizeof(float)) == 0;  // bit for bit
  }
  return a == b;
}

std::string valueText(const AttributeValue& v) {
  if (const auto* s = std::get_if<std::string>(&v)) {
    // A listing of inputs is long: its first line says enough.
    std::string text = s->substr(0, std::min(s->find('\n'), std::size_t{72}));
    if (text.size() < s->size()) text += "...";
    return "'" + text + "'";
  }
  if (const auto* i = std::get_if<int>(&v)) return std::to_string(*i);
  char number[32];
  std::snprintf(number, sizeof number, "%.9g", static_cast<double>(std::get<float>(v)));
  return number;
}

std::string rectangle(int x0, int y0, int x1, int y1) {
  return std::to_string(x0) + "," + std::to_string(y0) + "," + std::to_string(x1) + "," +
         std::to_string(y1);
}

ExrCompression compressionOf(const std::string& path, const Image& tile) {
  const Attribute* a = tile.findAttribute("compression");
  const auto* name = a ? std::get_if<std::string>(&a->value) : nullptr;
  if (name != nullptr) {
    if (*name == "none") return ExrCompression::None;
    if (*name == "zip") return ExrCompression::Zip;
    if (*name == "piz") return ExrCompression::Piz;
    if (*name == "dwaa") {
      // DWAA's blocks start at the data window's corner: a crop's lossy pixels are not the
      // full render's.
      throw InputError(path + ": compression dwaa is lossy, so its pixels differ from the " +
                       "full render's: render the tiles with none, zip or piz");
    }
  }
  throw InputError(path + ": compression " + (a ? valueText(a->value) : "missing") +
                   " is not one crossray writes (none, zip, piz)");
}

std::uint64_t countAttribute(const std::string& path, const Image& tile) {
  const Attribute* a = tile.findAttribute(kNonFiniteSamples);
  const auto* text = std::get_if<std::string>(&a->value);
  std::uint64_t n = 0;
  if (text != nullptr) {
    const char* end = text->data() + text->size();
    const auto [stop, error] = std::from_chars(text->data(), end, n);
    if (error == std::errc() && stop == end && !text->empty()) return n;
  }
  throw InputError(path + ": " + kNonFiniteSamples + " " + valueText(a->value) + " is not a count");
}

// readImage reports stored types for OpenEXR files only.
void requireExr(const std::string& path, const Image& tile) {
  if (tile.storedTypes.size() != tile.channels().size()) {
    throw InputError(path +
                     ": not an OpenEXR file (crossray merge takes the EXR tiles of "
                     "crossray trace --crop)");
  }
}

}  // namespace

TileMerge::TileMerge(std::uint64_t maxValues) : maxValues_(maxValues) {}

void TileMerge::start(const std::string& path, const Image& tile) {
  requireExr(path, tile);
  for (const char* name : kRequired) {
    if (tile.findAttribute(name) == nullptr) {
      throw InputError(path + ": not a crossray render: it has no " + name + " attribute");
    }
  }
  const std::string resolution =
      std::to_string(tile.fullWidth()) + "x" + std::to_string(tile.fullHeight());
  if (const Attribute* r = tile.findAttribute("crossray:resolution");
      !sameValue(r->value, AttributeValue(resolution))) {
    throw InputError(path + ": crossray:resolution " + valueText(r->value) +
                     " is not its display window, " + resolution);
  }
  for (std::size_t c = 0; c < tile.channels().size(); ++c) {
    const std::string& type = tile.storedTypes[c];
    if (type != "half" && type != "float") {
      throw InputError(path + ": channel " + tile.channels()[c].name + " is stored as " + type +
                       "; crossray writes half and float channels only");
    }
  }
  for (const FixedAttribute& f : fixedAttributes()) {
    const Attribute* a = tile.findAttribute(f.name);
    if (a == nullptr || !sameValue(a->value, f.value)) {
      throw InputError(path + ": " + f.name + " is " + (a ? valueText(a->value) : "missing") +
                       ", not " + valueText(f.value) + " as crossray writes it");
    }
  }
  compression_ = compressionOf(path, tile);
  shared_.clear();  // a first tile refused after this point leaves its successor first
  for (const Attribute& a : tile.attributes) {
    const bool matrix = std::any_of(tile.matrices.begin(), tile.matrices.end(),
                                    [&](const MatrixAttribute& m) { return m.name == a.name; });
    const bool known = matrix || a.name == "Software" || a.name == "compression" ||
                       a.name.rfind("crossray:", 0) == 0 || cryptomatte(a.name) ||
                       perTile(a.name) ||
                       std::any_of(fixedAttributes().begin(), fixedAttributes().end(),
                                   [&](const FixedAttribute& f) { return a.name == f.name; });
    if (!known) {
      throw InputError(path + ": attribute " + a.name +
                       " is not one crossray writes: the merge could not keep it");
    }
    if (!perTile(a.name)) shared_.push_back(a);
  }
  // The identity of the render first, so a tile of another scene or seed is refused for that.
  std::stable_sort(shared_.begin(), shared_.end(), [](const Attribute& a, const Attribute& b) {
    return requiredRank(a.name) < requiredRank(b.name);
  });
  const std::uint64_t values = std::uint64_t(tile.fullWidth()) * std::uint64_t(tile.fullHeight()) *
                               std::max<std::uint64_t>(tile.channels().size(), 4);
  if (values > maxValues_) {
    throw InputError(path + ": the full frame, " + resolution + " with " +
                     std::to_string(tile.channels().size()) + " channels, is over the " +
                     std::to_string(maxValues_) + " values an image may hold");
  }
  frame_ = Image::withoutChannels(tile.fullWidth(), tile.fullHeight());
  for (const ImageChannel& c : tile.channels()) frame_.addChannel(c.name);
  storedTypes_ = tile.storedTypes;
  matrices_ = tile.matrices;
  covered_.assign(std::size_t(tile.fullWidth()) * std::size_t(tile.fullHeight()), 0);
  firstPath_ = path;
}

void TileMerge::checkHeader(const std::string& path, const Image& tile) const {
  const std::string against = " but " + firstPath_ + " has ";
  const std::string why = " (tiles of different scenes, settings or builds do not merge)";
  if (tile.fullWidth() != frame_.width() || tile.fullHeight() != frame_.height()) {
    throw InputError(path + ": display window " + std::to_string(tile.fullWidth()) + "x" +
                     std::to_string(tile.fullHeight()) + against + std::to_string(frame_.width()) +
                     "x" + std::to_string(frame_.height()) + why);
  }
  requireExr(path, tile);
  std::string names, firstNames;
  for (std::size_t c = 0; c < tile.channels().size(); ++c) {
    names += (c ? " " : "") + tile.channels()[c].name + ":" + tile.storedTypes[c];
  }
  for (std::size_t c = 0; c < frame_.channels().size(); ++c) {
    firstNames += (c ? " " : "") + frame_.channels()[c].name + ":" + storedTypes_[c];
  }
  if (names != firstNames) {
    throw InputError(path + ": channels " + names + against + firstNames + why);
  }
  for (const Attribute& a : shared_) {
    const Attribute* mine = tile.findAttribute(a.name);
    if (mine == nullptr) {
      throw InputError(path + ": no " + a.name + " attribute" + against + valueText(a.value) + why);
    }
    if (!sameValue(mine->value, a.value)) {
      throw InputError(path + ": " + a.name + " is " + valueText(mine->value) + against +
                       valueText(a.value) + why);
    }
  }
  for (const Attribute& a : tile.attributes) {
    if (perTile(a.name)) continue;
    const bool shared = std::any_of(shared_.begin(), shared_.end(),
                                    [&](const Attribute& s) { return s.name == a.name; });
    if (!shared) {
      throw InputError(path + ": attribute " + a.name + " = " + valueText(a.value) + ", which " +
                       firstPath_ + " does not have" + why);
    }
  }
  for (const char* name : {kRenderTime, kNonFiniteSamples, kDateTime}) {
    const bool here = tile.findAttribute(name) != nullptr;
    const bool first = name == kRenderTime         ? hasRenderTime_
                       : name == kNonFiniteSamples ? hasNonFiniteSamples_
                                                   : hasDateTime_;
    if (here != first) {
      throw InputError(path + ": " + (here ? "has" : "has no") + " " + name + " attribute" +
                       against + (first ? "one" : "none") + why);
    }
  }
  // The exact matrices (the attributes compared above hold them as rounded text).
  bool sameMatrices = tile.matrices.size() == matrices_.size();
  for (std::size_t i = 0; sameMatrices && i < matrices_.size(); ++i) {
    sameMatrices = tile.matrices[i].name == matrices_[i].name &&
                   std::memcmp(tile.matrices[i].value.data(), matrices_[i].value.data(),
                               sizeof(float) * 16) == 0;
  }
  if (!sameMatrices) {
    throw InputError(path + ": its camera matrices differ from " + firstPath_ + "'s" + why);
  }
}

void TileMerge::add(const std::string& path, const Image& tile) {
  const bool first = placed_.empty();
  if (first) {
    start(path, tile);
    hasRenderTime_ = tile.findAttribute(kRenderTime) != nullptr;
    hasNonFiniteSamples_ = tile.findAttribute(kNonFiniteSamples) != nullptr;
    hasDateTime_ = tile.findAttribute(kDateTime) != nullptr;
  } else {
    checkHeader(path, tile);
  }
  Placed p{path,
           tile.originX(),
           tile.originY(),
           tile.originX() + tile.width(),
           tile.originY() + tile.height(),
           0.0f};
  if (p.x0 < 0 || p.y0 < 0 || p.x1 > frame_.width() || p.y1 > frame_.height()) {
    throw InputError(path + ": its pixels " + rectangle(p.x0, p.y0, p.x1, p.y1) +
                     " are not all inside the display window 0,0," +
                     std::to_string(frame_.width()) + "," + std::to_string(frame_.height()));
  }
  for (const Placed& q : placed_) {
    if (q.path == path) throw InputError(path + " is given twice");
    const int x0 = std::max(p.x0, q.x0), y0 = std::max(p.y0, q.y0);
    const int x1 = std::min(p.x1, q.x1), y1 = std::min(p.y1, q.y1);
    if (x0 < x1 && y0 < y1) {
      throw InputError(path + " (" + rectangle(p.x0, p.y0, p.x1, p.y1) + ") overlaps " + q.path +
                       " (" + rectangle(q.x0, q.y0, q.x1, q.y1) + ") in " +
                       rectangle(x0, y0, x1, y1));
    }
  }
  const std::size_t width = std::size_t(tile.width());
  for (std::size_t c = 0; c < tile.channels().size(); ++c) {
    const ImageChannel& from = tile.channels()[c];
    for (std::size_t i = 0; i < from.values.size(); ++i) {
      if (std::isnan(from.values[i])) {
        // The tracer leaves non-finite samples out of its pixels (crossray:nonFiniteSamples
        // counts them): a NaN in a tile is damage, and a merged frame stays NaN-free.
        throw InputError(path + ": channel " + from.name + " is NaN at pixel (" +
                         std::to_string(p.x0 + int(i % width)) + ", " +
                         std::to_string(p.y0 + int(i / width)) + ")");
      }
    }
  }
  std::uint64_t nonFinite = 0;
  if (hasNonFiniteSamples_) nonFinite = countAttribute(path, tile);
  if (const Attribute* t = tile.findAttribute(kRenderTime)) {
    const auto* seconds = std::get_if<float>(&t->value);
    if (seconds == nullptr || !(*seconds >= 0.0f)) {
      throw InputError(path + ": " + kRenderTime + " " + valueText(t->value) +
                       " is not a number of seconds");
    }
    p.renderSeconds = *seconds;
  }
  std::string dateTime;
  if (const Attribute* d = tile.findAttribute(kDateTime)) {
    // "YYYY:MM:DD HH:MM:SS" sorts as text.
    const auto* text = std::get_if<std::string>(&d->value);
    if (text == nullptr) throw InputError(path + ": " + kDateTime + " is not text");
    dateTime = *text;
  }
  // Checked in full before any pixel is copied: a refused tile leaves the frame as it was.
  const std::size_t frameWidth = std::size_t(frame_.width());
  for (std::size_t c = 0; c < tile.channels().size(); ++c) {
    const std::vector<float>& from = tile.channels()[c].values;
    std::vector<float>& to = frame_.findChannel(tile.channels()[c].name)->values;
    for (int y = p.y0; y < p.y1; ++y) {
      const std::size_t row = std::size_t(y - p.y0) * width;
      std::copy(from.begin() + std::ptrdiff_t(row), from.begin() + std::ptrdiff_t(row + width),
                to.begin() + std::ptrdiff_t(std::size_t(y) * frameWidth + std::size_t(p.x0)));
    }
  }
  for (int y = p.y0; y < p.y1; ++y) {
    std::fill_n(covered_.begin() + std::ptrdiff_t(std::size_t(y) * frameWidth + std::size_t(p.x0)),
                width, std::uint8_t{1});
  }
  nonFiniteSamples_ += nonFinite;
  latestDateTime_ = std::max(latestDateTime_, dateTime);
  placed_.push_back(p);
}

MergedExr TileMerge::finish(const std::string& commandLine) {
  if (placed_.empty()) throw InputError("no tiles to merge");
  // The uncovered pixels as rectangles: runs of each row, a run extending the rectangle above
  // it when it spans the same columns (a missing tile comes out as its own rectangle).
  struct Run {
    int x0, x1, y0;
  };
  std::vector<Run> open;
  std::vector<Placed> missing;
  std::uint64_t missingPixels = 0;
  const int w = frame_.width(), h = frame_.height();
  for (int y = 0; y <= h; ++y) {
    std::vector<Run> row;
    for (int x = 0; y < h && x < w;) {
      if (covered_[std::size_t(y) * std::size_t(w) + std::size_t(x)] != 0) {
        ++x;
        continue;
      }
      int end = x;
      while (end < w && covered_[std::size_t(y) * std::size_t(w) + std::size_t(end)] == 0) ++end;
      row.push_back({x, end, y});
      missingPixels += std::uint64_t(end - x);
      x = end;
    }
    for (const Run& r : open) {
      const auto same = std::find_if(row.begin(), row.end(),
                                     [&](const Run& n) { return n.x0 == r.x0 && n.x1 == r.x1; });
      if (same != row.end()) {
        same->y0 = r.y0;
      } else {
        missing.push_back({"", r.x0, r.y0, r.x1, y, 0.0f});
      }
    }
    open = std::move(row);
  }
  if (!missing.empty()) {
    std::sort(missing.begin(), missing.end(), [](const Placed& a, const Placed& b) {
      return a.y0 != b.y0 ? a.y0 < b.y0 : a.x0 < b.x0;
    });
    std::string list;
    constexpr std::size_t kListed = 32;
    for (std::size_t i = 0; i < missing.size() && i < kListed; ++i) {
      const Placed& m = missing[i];
      list += "\n  " + rectangle(m.x0, m.y0, m.x1, m.y1);
    }
    if (missing.size() > kListed) {
      list += "\n  and " + std::to_string(missing.size() - kListed) + " more";
    }
    throw InputError(std::to_string(missingPixels) + " pixels of the " + std::to_string(w) + "x" +
                     std::to_string(h) + " frame are in no tile (" +
                     std::to_string(placed_.size()) + (placed_.size() == 1 ? " tile" : " tiles") +
                     " given); missing, as x0,y0,x1,y1:" + list);
  }

  MergedExr merged;
  merged.image = std::move(frame_);
  merged.compression = compression_;
  for (std::size_t c = 0; c < storedTypes_.size(); ++c) {
    if (storedTypes_[c] == "half") merged.halfChannels.push_back(merged.image.channels()[c].name);
  }
  merged.matrices = matrices_;
  merged.tiles = placed_.size();
  if (hasDateTime_) merged.attributes.push_back({kDateTime, latestDateTime_});
  for (const Attribute& a : shared_) {
    if (a.name == "Software" || a.name.rfind("crossray:", 0) == 0 || cryptomatte(a.name)) {
      merged.attributes.push_back(a);
    }
  }
  merged.attributes.push_back({kCommandLine, commandLine});
  if (hasRenderTime_) {
    // Summed in the tiles' order in the frame, so the argument order does not change it.
    std::vector<Placed> order = placed_;
    std::sort(order.begin(), order.end(), [](const Placed& a, const Placed& b) {
      return a.y0 != b.y0 ? a.y0 < b.y0 : a.x0 < b.x0;
    });
    double seconds = 0.0;
    for (const Placed& q : order) seconds += q.renderSeconds;
    merged.attributes.push_back({kRenderTime, float(seconds)});
  }
  if (hasNonFiniteSamples_) {
    merged.attributes.push_back({kNonFiniteSamples, std::to_string(nonFiniteSamples_)});
  }
  return merged;
}

MergedExr mergeTiles(const std::vector<std::string>& paths, const std::string& commandLine) {
  TileMerge merge(kMaxReadValues);
  for (const std::string& path : paths) merge.add(path, readImage(path));
  return merge.finish(commandLine);
}

std::vector<unsigned char> encodeMergedExr(const MergedExr& merged) {
  return encodeExr(merged.image, merged.compression, merged.halfChannels, merged.attributes,
                   merged.matrices, 0);
}

}  // namespace crossray
