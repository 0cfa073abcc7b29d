#include "cli/render_output.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <limits>
#include <sstream>

#include "cli/args.hpp"
#include "export/export_common.hpp"
#include "image/cryptomatte.hpp"
#include "image/image_io.hpp"
#include "image/sha256.hpp"
#include "math/errors.hpp"
#include "math/input_files.hpp"
#include "math/libm_variant.hpp"
#include "scene/camera.hpp"
#include "version.hpp"

namespace crossray::cli {

AovRequest parseAovs(const std::string& command, const std::string& text) {
  if (text == "none") return {};
  AovRequest aovs;
  std::istringstream in(text);
  std::string name;
  while (std::getline(in, name, ',')) {
    if (name == "all")
      aovs.layers.insert(aovs.layers.end(), {Aov::Depth, Aov::Normal, Aov::Albedo, Aov::ObjectId});
    else if (name == "depth")
      aovs.layers.push_back(Aov::Depth);
    else if (name == "normal")
      aovs.layers.push_back(Aov::Normal);
    else if (name == "albedo")
      aovs.layers.push_back(Aov::Albedo);
    else if (name == "id")
      aovs.layers.push_back(Aov::ObjectId);
    else if (name == "cryptomatte")
      aovs.cryptomatte = true;
    else
      throw UsageError(command + ": unknown AOV '" + name +
                       "' (depth, normal, albedo, id, cryptomatte, all, none)");
  }
  return aovs;
}

void checkCryptomatteCompression(const std::string& command, const AovRequest& aovs,
                                 const std::optional<ExrCompression>& compression) {
  if (aovs.cryptomatte && compression == ExrCompression::Dwaa) {
    throw UsageError(command +
                     ": --compression dwaa is lossy on the CryptoObject R and B channels, which "
                     "hold the Cryptomatte ids: use none, zip or piz with --aov cryptomatte");
  }
}

std::vector<std::string> objectNames(const SceneDesc& scene) {
  std::vector<std::string> names;
  names.reserve(scene.objects.size());
  for (std::size_t i = 0; i < scene.objects.size(); ++i) {
    const std::string& name = scene.objects[i].name;
    names.push_back(name.empty() ? objectLabel(scene, i) : name);
  }
  return names;
}

void addObjectIds(Image& image, WriteOptions& write, const AovRequest& aovs, const SceneDesc& scene,
                  const Frame& frame) {
  const bool ids =
      std::find(aovs.layers.begin(), aovs.layers.end(), Aov::ObjectId) != aovs.layers.end();
  if (!ids && !aovs.cryptomatte) return;
  const std::vector<std::string> names = objectNames(scene);
  if (ids) write.metadata.push_back({"idManifest", idManifest(names)});
  if (aovs.cryptomatte) {
    addCryptomatteChannels(image, frame, names);
    const std::vector<Attribute> header = cryptomatteAttributes(names);
    write.exrAttributes.insert(write.exrAttributes.end(), header.begin(), header.end());
  }
}

std::vector<std::string> outputPaths(const std::string& command,
                                     const std::vector<std::string>& given) {
  namespace fs = std::filesystem;
  if (given.empty() || given.front().empty()) throw UsageError(command + ": -o OUTPUT is required");
  std::vector<fs::path> normalised;
  for (std::size_t i = 0; i < given.size(); ++i) {
    validateOutputPath(given[i]);
    std::error_code ec;
    normalised.push_back(fs::weakly_canonical(fs::absolute(given[i]), ec));
    for (std::size_t j = 0; j < i; ++j) {
      if (given[i] == given[j]) throw UsageError(command + ": -o " + given[i] + " given twice");
      if (normalised[i] == normalised[j] || sameFile(given[i], given[j])) {
        throw UsageError(command + ": -o " + given[j] + " and -o " + given[i] +
                         " are the same file");
      }
    }
  }
  return given;
}

std::string joinedPaths(const std::vector<std::string>& paths) {
  std::string out;
  for (const std::string& p : paths) out += (out.empty() ? "" : ", ") + p;
  return out;
}

std::string commandLine(const std::string& command, int argc, char** argv) {
  std::string line = "crossray " + command;
  for (int i = 0; i < argc; ++i) line += std::string(" ") + argv[i];
  return line;
}

void refuseOverwritingInputs(const std::vector<std::string>& outputs, const SceneDesc& scene) {
  for (const std::string& input : sceneInputFiles(scene)) {
    for (const std::string& output : outputs) {
      if (sameFile(output, input)) {
        throw InputError("-o " + output + " is the input file " + input +
                         " (by device and inode): refusing to overwrite an input");
      }
    }
  }
}

std::string inputListing(const SceneDesc& scene) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::path base = fs::weakly_canonical(fs::absolute(scene.sourceFile, ec).parent_path(), ec);
  std::string listing;
  for (const std::string& file : sceneInputFiles(scene)) {
    const fs::path canonical = fs::weakly_canonical(fs::absolute(file, ec), ec);
    fs::path shown = ec ? fs::path(file) : canonical.lexically_relative(base);
    if (shown.empty()) shown = canonical;
    listing += sha256File(file) + "  " + shown.generic_string() + "\n";
  }
  return listing;
}

OptionSpec compressionOption() {
  return {"compression", "none|zip|piz|dwaa",
          "EXR compression (default zip, piz for half floats); none, zip and piz are lossless, "
          "dwaa is LOSSY on R G B and albedo (other layers stay exact)"};
}

std::optional<ExrCompression> parseCompression(const std::string& command,
                                               const std::optional<std::string>& text) {
  if (!text) return std::nullopt;
  if (*text == "none") return ExrCompression::None;
  if (*text == "zip") return ExrCompression::Zip;
  if (*text == "piz") return ExrCompression::Piz;
  if (*text == "dwaa") return ExrCompression::Dwaa;
  throw UsageError(command + ": --compression must be none, zip, piz or dwaa, got '" + *text + "'");
}

OptionSpec exposureOption() {
  return {"exposure", "EV",
          "PNG/JPEG only: multiply the scene-linear colour by 2^EV before the display transform "
          "(default 0; recorded as crossray:exposure); EXR output stays unscaled"};
}

float parseExposure(const std::string& command, const std::optional<std::string>& text) {
  if (!text) return 0.0f;
  float value = 0.0f;
  const char* end = text->data() + text->size();
  const auto [stop, error] = std::from_chars(text->data(), end, value);
  // 2^64 and 2^-64 are still normal floats, and no render needs more than 64 stops either way.
  if (error != std::errc() || stop != end || text->empty() || !(std::abs(value) <= 64.0f)) {
    throw UsageError(command + ": --exposure must be a number of stops in [-64, 64], got '" +
                     *text + "'");
  }
  return value;
}

float parseDepthMiss(const std::string& command, const std::optional<std::string>& text) {
  constexpr float kInfinity = std::numeric_limits<float>::infinity();
  if (!text || *text == "inf") return kInfinity;
  double value = 0.0;
  const char* end = text->data() + text->size();
  const auto [stop, error] = std::from_chars(text->data(), end, value);
  // Finite in float: a value past float's range would be written as infinity after all.
  if (error != std::errc() || stop != end || text->empty() ||
      !(std::abs(value) <= double(std::numeric_limits<float>::max()))) {
    throw UsageError(command + ": --z-miss must be inf or a finite number, got '" + *text + "'");
  }
  return static_cast<float>(value);
}

std::optional<std::string> unlitSceneWarning(const SceneDesc& scene) {
  if (!scene.defaultLighting.empty()) {
    return scene.sourceFile +
           ": the file has no lights and no environment; crossray lights it with " +
           scene.defaultLighting;
  }
  const auto positive = [](const Color& c) { return c.r > 0.0 || c.g > 0.0 || c.b > 0.0; };
  const bool lit = std::any_of(scene.lights.begin(), scene.lights.end(),
                               [&](const LightDesc& l) { return positive(l.color); });
  const bool emissive = std::any_of(scene.objects.begin(), scene.objects.end(), [&](const auto& o) {
    return positive(scene.materials[o.material].emission);
  });
  const bool environment = scene.environment && scene.environment->intensity > 0.0;
  if (lit || emissive || environment) return std::nullopt;
  return scene.sourceFile +
         ": nothing lights the scene (no light, no emissive object, no environment): only the "
         "ambient term and the background will show";
}

std::optional<std::string> blackImageWarning(const SceneDesc& scene, const Frame& frame) {
  const bool black = std::all_of(frame.rgba.begin(), frame.rgba.end(), [](const Vec4f& c) {
    return c.r == 0.0f && c.g == 0.0f && c.b == 0.0f;
  });
  if (!black) return std::nullopt;
  return scene.sourceFile +
         ": the rendered image is entirely black (R, G and B are 0 in every "
         "pixel)";
}

std::vector<MatrixAttribute> cameraMatrices(const SceneDesc& scene) {
  const Camera camera(scene.camera, scene.film.width, scene.film.height);
  const Mat4 view = camera.viewMatrix();
  // OpenEXR's camera space looks down +z: crossray's with z negated.
  Mat4 flipZ(1.0);
  flipZ[2][2] = -1.0;
  // GL's normalized device coordinates [-1, 1] (y up) to OpenEXR's NDC [0, 1] (y down), z to
  // [0, 1], applied before the division by w (column-major: m[column][row]).
  Mat4 toNdc(0.0);
  toNdc[0][0] = 0.5;
  toNdc[1][1] = -0.5;
  toNdc[2][2] = 0.5;
  toNdc[3] = Vec4(0.5, 0.5, 0.5, 1.0);
  // A column-vector matrix C (glm's m[column][row]) is the row-vector matrix C^T, whose
  // [row][column] is glm's m[row][column]: the same 16 numbers in the same order.
  const auto rowVector = [](const Mat4& m) {
    std::array<float, 16> v{};
    for (int i = 0; i < 4; ++i) {
      for (int j = 0; j < 4; ++j) v[std::size_t(4 * i + j)] = static_cast<float>(m[i][j]);
    }
    return v;
  };
  return {{"worldToCamera", rowVector(flipZ * view)},
          {"worldToNDC", rowVector(toNdc * camera.projectionMatrix() * view)}};
}

std::vector<Attribute> commonMetadata(const std::string& command, int argc, char** argv,
                                      const SceneDesc& scene, int samples, float depthMiss) {
  const std::string& scenePath = scene.sourceFile;
  const FilmDesc& film = scene.film;
  const std::string inputs = inputListing(scene);
  // An int attribute where it can be one (OpenEXR's ints are 32-bit), else exact as text.
  const AttributeValue seed = film.seed <= std::uint64_t(std::numeric_limits<int>::max())
                                  ? AttributeValue(static_cast<int>(film.seed))
                                  : AttributeValue(std::to_string(film.seed));
  const Camera camera(scene.camera, film.width, film.height);
  std::vector<Attribute> view;
  if (scene.camera.projection == Projection::Perspective) {
    // (5.27), (5.28): tan(horizontal / 2) = 1 / e, tan(vertical / 2) = a / e.
    const double degrees = 180.0 / kPi;
    view = {
        {"projection", std::string("perspective")},
        {"horizontalFov", float(2.0 * std::atan(1.0 / camera.focalLength()) * degrees)},
        {"verticalFov", float(2.0 * std::atan(camera.aspect() / camera.focalLength()) * degrees)}};
  } else {
    const double width = 2.0 * scene.camera.orthoHalfWidth;
    view = {{"projection", std::string("orthographic")},
            {"orthoWidth", float(width)},
            {"orthoHeight", float(width * camera.aspect())}};
  }
  std::vector<Attribute> metadata{
      {"version", std::string(kVersion)},
      {"gitCommit", std::string(kGitCommit)},
      {"commandLine", commandLine(command, argc, argv)},
      {"sceneFile", scenePath},
      {"sceneSha256", sha256File(scenePath)},
      {"inputs", inputs},
      {"inputsSha256", sha256Hex(inputs)},
      {"libm", libmVariant()},
      {"resolution", std::to_string(film.width) + "x" + std::to_string(film.height)},
      {"samples", samples},
      {"seed", seed},
      {"pipeline", command},
  };
  metadata.insert(metadata.end(), view.begin(), view.end());
  metadata.push_back({"zMiss", depthMiss});
  return metadata;
}

}  // namespace crossray::cli
