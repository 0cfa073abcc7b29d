// The Python module `crossray` (docs/python.md): what test harnesses do with the command,
// as calls that return NumPy arrays. Scenes load through the scene layer's loaders, the tracer
// renders in-process, the raster pipeline through its run-time module (math/modules.hpp, as
// `crossray raster` opens it: OSMesa and LLVM are never linked here), images are read and
// compared by the image layer (`crossray diff`'s compareImages and compareJson).
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <cstdint>
#include <cstring>
#include <limits>
#include <mutex>
#include <optional>
#include <span>
#include <sstream>
#include <string>
#include <variant>
#include <vector>

#include "accel/embree_isa.hpp"
#include "frame/frame.hpp"
#include "image/compare.hpp"
#include "image/image.hpp"
#include "image/image_io.hpp"
#include "math/errors.hpp"
#include "math/modules.hpp"
#include "raster_module/raster_module.hpp"
#include "scene/gltf_loader.hpp"
#include "scene/scene.hpp"
#include "scene/scene_loader.hpp"
#include "trace/render.hpp"

namespace py = pybind11;

namespace crossray {
namespace {

static_assert(sizeof(Vec3f) == 3 * sizeof(float) && sizeof(Vec4f) == 4 * sizeof(float),
              "the frame's pixels are copied as packed floats");

// The scene file's limits (scene/scene_loader.hpp; docs/scene-format.md, "Film" and "Render
// settings"): an override may ask for what a file may say.
constexpr int kMaxFilmSide = kMaxImageSide;
constexpr std::int64_t kMaxFilmPixels = kMaxImagePixels;
constexpr int kMaxTraceSpp = kMaxSamplesPerPixel;
constexpr int kMaxRasterSamples = 256;  // `crossray raster --spp`'s limit
constexpr int kMaxDepth = 64;

// A path argument: str or os.PathLike, as open() takes.
std::string pathText(const py::handle& value, const char* what) {
  if (!py::isinstance<py::str>(value) && !py::hasattr(value, "__fspath__")) {
    throw py::type_error(std::string(what) + " must be a path (str or os.PathLike), got " +
                         std::string(py::str(py::type::of(value).attr("__name__"))));
  }
  const py::object path = py::module_::import("os").attr("fspath")(value);
  if (!py::isinstance<py::str>(path)) throw py::type_error(std::string(what) + " must be text");
  return path.cast<std::string>();
}

void checkRange(const char* name, std::int64_t value, std::int64_t low, std::int64_t high) {
  if (value < low || value > high) {
    throw py::value_error(std::string(name) + " must be an integer in [" + std::to_string(low) +
                          ", " + std::to_string(high) + "], got " + std::to_string(value));
  }
}

struct PyScene {
  SceneDesc desc;
  std::string path;
};

PyScene loadScenePath(const std::string& path, std::optional<int> gltfScene,
                      const std::optional<std::string>& camera,
                      const std::vector<std::string>& defines) {
  if (gltfScene) checkRange("gltf_scene", *gltfScene, 0, 1 << 30);
  if (gltfScene && !isGltfPath(path)) {
    throw py::value_error("gltf_scene applies only to .gltf and .glb files");
  }
  if (camera && !isGltfPath(path))
    throw py::value_error("camera applies only to .gltf and .glb files");
  if (!defines.empty() && isGltfPath(path)) {
    throw py::value_error(
        "defines apply to YAML scene files (docs/scene-format.md, \"Overrides\")");
  }
  py::gil_scoped_release release;
  if (isGltfPath(path)) {
    GltfOptions options;
    if (gltfScene) options.scene = *gltfScene;
    if (camera) options.camera = *camera;
    return {loadGltfScene(path, options), path};
  }
  std::vector<SceneOverride> overrides;
  for (const std::string& text : defines) overrides.push_back(parseSceneOverride(text));
  return {loadScene(path, overrides), path};
}

// The scene argument of the render calls: a loaded crossray.Scene or a path to load.
PyScene sceneArgument(const py::handle& value) {
  if (py::isinstance<PyScene>(value)) return value.cast<const PyScene&>();
  return loadScenePath(pathText(value, "scene"), std::nullopt, std::nullopt, {});
}

// The overrides both pipelines take, applied to the scene's copy as the command applies its
// options.
struct Overrides {
  std::optional<int> width, height, spp, maxDepth;
  std::optional<std::uint64_t> seed;
  std::optional<bool> shadows;
  int threads = 0;
};

// Checked before the scene is loaded: a bad argument must not cost a load.
void checkOverrides(const Overrides& o, int maxSpp) {
  if (o.width.has_value() != o.height.has_value())
    throw py::value_error("give both width and height, or neither");
  if (o.width) {
    checkRange("width", *o.width, 1, kMaxFilmSide);
    checkRange("height", *o.height, 1, kMaxFilmSide);
    if (std::int64_t(*o.width) * *o.height > kMaxFilmPixels)
      throw py::value_error("width x height is more than 2^28 pixels");
  }
  if (o.spp) checkRange("spp", *o.spp, 1, maxSpp);
  if (o.maxDepth) checkRange("max_depth", *o.maxDepth, 0, kMaxDepth);
  checkRange("threads", o.threads, 0, 1024);
}

void applyFilmAndSettings(SceneDesc& scene, const Overrides& o) {
  if (o.width) resizeFilm(scene, *o.width, *o.height);
  if (o.maxDepth) scene.settings.maxDepth = *o.maxDepth;
  if (o.shadows) scene.settings.shadows = *o.shadows;
}

// A render's frame as arrays: the beauty RGBA and the AOV layers (docs/python.md).
struct PyRender {
  std::string pipeline;
  py::array_t<float> beauty, depth, normal, albedo;
  py::array_t<std::uint32_t> id;
  std::vector<std::string> warnings;
  py::dict stats;
};

template <class T, class Pixel>
py::array_t<T> arrayOf(const std::vector<Pixel>& pixels, std::vector<py::ssize_t> shape) {
  py::array_t<T> array(shape);
  std::memcpy(array.mutable_data(), pixels.data(), pixels.size() * sizeof(Pixel));
  return array;
}

PyRender renderOf(std::string pipeline, const Frame& frame, std::vector<std::string> warnings) {
  const py::ssize_t h = frame.height(), w = frame.width();
  PyRender r;
  r.pipeline = std::move(pipeline);
  r.beauty = arrayOf<float>(frame.rgba, {h, w, 4});
  r.depth = arrayOf<float>(frame.depth, {h, w});
  r.normal = arrayOf<float>(frame.normal, {h, w, 3});
  r.albedo = arrayOf<float>(frame.albedo, {h, w, 3});
  r.id = arrayOf<std::uint32_t>(frame.objectId, {h, w});
  r.warnings = std::move(warnings);
  return r;
}

std::vector<std::string> joined(std::vector<std::string> a, const std::vector<std::string>& b) {
  a.insert(a.end(), b.begin(), b.end());
  return a;
}

PyRender trace(const py::handle& sceneArg, const Overrides& o, int tileSize, bool strict) {
  checkOverrides(o, kMaxTraceSpp);
  checkRange("tile_size", tileSize, 1, 4096);
  PyScene scene = sceneArgument(sceneArg);
  applyFilmAndSettings(scene.desc, o);
  if (o.spp) scene.desc.film.samplesPerPixel = *o.spp;
  if (o.seed) scene.desc.film.seed = *o.seed;
  TraceOptions options;
  options.threads = o.threads;
  options.tileSize = tileSize;
  options.strictTextures = strict;
  options.embreeIsaConfig = embreeIsaConfigFromEnvironment();
  TraceResult result;
  {
    py::gil_scoped_release release;
    result = traceScene(scene.desc, options);
  }
  PyRender r = renderOf("trace", result.frame, joined(scene.desc.warnings, result.warnings));
  r.stats["spp"] = scene.desc.film.samplesPerPixel;
  r.stats["seed"] = scene.desc.film.seed;
  r.stats["max_depth"] = scene.desc.settings.maxDepth;
  r.stats["shadows"] = scene.desc.settings.shadows;
  r.stats["embree_isa"] = result.embreeIsa;
  r.stats["build_seconds"] = result.buildSeconds;
  r.stats["render_seconds"] = result.renderSeconds;
  r.stats["non_finite_samples"] = result.nonFiniteSamples;
  r.stats["pixels_without_samples"] = result.pixelsWithoutSamples;
  py::dict rays;
  rays["primary"] = result.rays.primary;
  rays["shadow"] = result.rays.shadow;
  rays["reflection"] = result.rays.reflection;
  rays["refraction"] = result.rays.refraction;
  r.stats["rays"] = rays;
  return r;
}

PyRender raster(const py::handle& sceneArg, const Overrides& o, std::optional<int> tessellation,
                int shadowMapSize, bool strict) {
  checkOverrides(o, kMaxRasterSamples);
  if (tessellation) checkRange("tessellation", *tessellation, 1, 256);
  checkRange("shadow_map_size", shadowMapSize, 1, 65536);
  PyScene scene = sceneArgument(sceneArg);
  applyFilmAndSettings(scene.desc, o);
  RasterOptions options;
  options.threads = o.threads;
  options.strictTextures = strict;
  options.tessellationLevel = tessellation;
  options.shadowMapSize = shadowMapSize;
  options.samples = o.spp.value_or(1);
  RasterResult result;
  {
    py::gil_scoped_release release;
    // One OSMesa context at a time: llvmpipe takes its thread count from the environment
    // when a context is made.
    static std::mutex mutex;
    const std::lock_guard<std::mutex> lock(mutex);
    const RasterModule& module = moduleTable<RasterModule>(kRasterModuleFile, kRasterModuleEntry);
    result = module.rasterScene(scene.desc, options);
  }
  PyRender r = renderOf("raster", result.frame, joined(scene.desc.warnings, result.warnings));
  r.stats["samples"] = result.samples;
  r.stats["max_depth"] = scene.desc.settings.maxDepth;
  r.stats["shadows"] = scene.desc.settings.shadows;
  r.stats["triangles"] = result.triangles;
  r.stats["render_seconds"] = result.renderSeconds;
  r.stats["renderer"] = result.renderer;
  return r;
}

// An image file as the image layer reads it.
struct PyImage {
  Image image;
  std::string path;
};

py::array_t<float> channelArray(const Image& image, const std::string& name) {
  const ImageChannel* c = image.findChannel(name);
  if (c == nullptr) throw py::key_error("the image has no channel '" + name + "'");
  return arrayOf<float>(c->values, {image.height(), image.width()});
}

// The channels `names` as one (H, W, len(names)) array; None unless the image has all of them.
py::object layerArray(const Image& image, const std::vector<std::string>& names) {
  std::vector<const ImageChannel*> channels;
  for (const std::string& name : names) {
    channels.push_back(image.findChannel(name));
    if (channels.back() == nullptr) return py::none();
  }
  const std::size_t n = channels.size(), pixels = std::size_t(image.width()) * image.height();
  py::array_t<float> array(
      {py::ssize_t(image.height()), py::ssize_t(image.width()), py::ssize_t(n)});
  float* out = array.mutable_data();
  for (std::size_t i = 0; i < pixels; ++i) {
    for (std::size_t k = 0; k < n; ++k) out[i * n + k] = channels[k]->values[i];
  }
  return array;
}

std::vector<std::string> namesOf(std::span<const std::string_view> names) {
  return {names.begin(), names.end()};
}

py::object attributeValue(const AttributeValue& value) {
  return std::visit([](const auto& v) -> py::object { return py::cast(v); }, value);
}

// An array argument of compare(): float32, (H, W) or (H, W, C) for C in 1..4.
py::array_t<float, py::array::c_style> floatArray(const py::handle& value,
                                                  const std::string& what) {
  const py::array array = py::array::ensure(value);
  if (!array) throw py::type_error(what + " must be a NumPy array");
  if (!array.dtype().is(py::dtype::of<float>())) {
    throw py::type_error(what + " has dtype " + std::string(py::str(array.dtype())) +
                         ", expected float32 (convert it with .astype(numpy.float32))");
  }
  return py::array_t<float, py::array::c_style>::ensure(array);
}

std::string shapeText(const py::array& a) {
  std::string text = "(";
  for (py::ssize_t i = 0; i < a.ndim(); ++i) text += (i ? ", " : "") + std::to_string(a.shape(i));
  return text + (a.ndim() == 1 ? ",)" : ")");
}

void checkImageSize(py::ssize_t height, py::ssize_t width, const std::string& what,
                    const py::array& a) {
  if (height < 1 || width < 1 || height > kMaxImageDimension || width > kMaxImageDimension) {
    throw py::value_error(what + " has shape " + shapeText(a) + ": each side must be in [1, " +
                          std::to_string(kMaxImageDimension) + "]");
  }
}

// An (H, W, C) array as an image of C channels, named as OIIO names a file's channels of that
// count (Y; Y A; R G B; R G B A).
Image imageFromArray(const py::handle& value, const std::string& what) {
  const auto array = floatArray(value, what);
  if (array.ndim() != 2 && array.ndim() != 3) {
    throw py::value_error(what + " has shape " + shapeText(array) +
                          ", expected (H, W) or (H, W, C) with C in 1..4");
  }
  const py::ssize_t h = array.shape(0), w = array.shape(1);
  const py::ssize_t n = array.ndim() == 2 ? 1 : array.shape(2);
  if (n < 1 || n > 4) {
    throw py::value_error(what + " has shape " + shapeText(array) +
                          ", expected (H, W) or (H, W, C) with C in 1..4");
  }
  checkImageSize(h, w, what, array);
  static const char* const kNames[4][4] = {
      {"Y"}, {"Y", "A"}, {"R", "G", "B"}, {"R", "G", "B", "A"}};
  Image image = Image::withoutChannels(int(w), int(h));
  const float* in = array.data();
  for (py::ssize_t k = 0; k < n; ++k) {
    ImageChannel& c = image.addChannel(kNames[n - 1][k]);
    for (std::size_t i = 0; i < c.values.size(); ++i) c.values[i] = in[i * std::size_t(n) + k];
  }
  return image;
}

// A dict of channel name -> (H, W) float32 array, in the dict's order.
Image imageFromDict(const py::dict& channels, const std::string& what) {
  if (channels.empty()) throw py::value_error(what + " has no channels");
  Image image;
  bool first = true;
  for (const auto& [key, value] : channels) {
    if (!py::isinstance<py::str>(key)) throw py::type_error(what + ": channel names must be str");
    const std::string name = key.cast<std::string>();
    const std::string label = what + "['" + name + "']";
    const auto array = floatArray(value, label);
    if (array.ndim() != 2) {
      throw py::value_error(label + " has shape " + shapeText(array) + ", expected (H, W)");
    }
    if (first) {
      checkImageSize(array.shape(0), array.shape(1), label, array);
      image = Image::withoutChannels(int(array.shape(1)), int(array.shape(0)));
      first = false;
    } else if (array.shape(0) != image.height() || array.shape(1) != image.width()) {
      throw py::value_error(label + " has shape " + shapeText(array) + ", the other channels (" +
                            std::to_string(image.height()) + ", " + std::to_string(image.width()) +
                            ")");
    }
    try {
      ImageChannel& c = image.addChannel(name);
      std::memcpy(c.values.data(), array.data(), c.values.size() * sizeof(float));
    } catch (const InputError& e) { throw py::value_error(what + ": " + e.what()); }
  }
  return image;
}

// A crossray.Render as the image an EXR of it holds (every AOV, Z +inf where nothing was hit).
Image imageFromRender(const PyRender& r) {
  Frame frame{int(r.beauty.shape(1)), int(r.beauty.shape(0))};
  const auto copy = [](const auto& array, auto& pixels) {
    std::memcpy(pixels.data(), array.data(), pixels.size() * sizeof(pixels[0]));
  };
  copy(r.beauty, frame.rgba);
  copy(r.depth, frame.depth);
  copy(r.normal, frame.normal);
  copy(r.albedo, frame.albedo);
  copy(r.id, frame.objectId);
  return toImage(frame, {Aov::Depth, Aov::Normal, Aov::Albedo, Aov::ObjectId});
}

// Either image of compare(): a path, a crossray.Image, a crossray.Render, an array or a dict of
// channels; its name is the one the JSON's imageA/imageB carry.
Image compareOperand(const py::handle& value, const std::string& what, std::string& name) {
  if (py::isinstance<PyImage>(value)) {
    const PyImage& image = value.cast<const PyImage&>();
    name = image.path;
    return image.image;
  }
  if (py::isinstance<PyRender>(value)) {
    const PyRender& render = value.cast<const PyRender&>();
    name = "<" + render.pipeline + " render>";
    return imageFromRender(render);
  }
  if (py::isinstance<py::dict>(value)) {
    name = "<dict>";
    return imageFromDict(value.cast<py::dict>(), what);
  }
  if (py::isinstance<py::array>(value)) {
    name = "<array>";
    return imageFromArray(value, what);
  }
  if (py::isinstance<py::str>(value) || py::hasattr(value, "__fspath__")) {
    name = pathText(value, what.c_str());
    py::gil_scoped_release release;
    return readImage(name);
  }
  throw py::type_error(what + " must be a path, crossray.Image, crossray.Render, NumPy array " +
                       "or dict of channel arrays, got " +
                       std::string(py::str(py::type::of(value).attr("__name__"))));
}

double threshold(const char* name, double value) {
  if (!(value >= 0.0)) {
    throw py::value_error(std::string(name) + " must be a number >= 0 (inf allowed), got " +
                          formatNumber(value));
  }
  return value;
}

std::vector<std::string> channelList(const py::object& channels) {
  std::vector<std::string> names;
  if (channels.is_none()) return names;
  if (py::isinstance<py::str>(channels)) {
    // "R,G,B", as `crossray diff --channels` takes it.
    std::istringstream in(channels.cast<std::string>());
    for (std::string item; std::getline(in, item, ',');) names.push_back(item);
  } else {
    names = channels.cast<std::vector<std::string>>();
  }
  if (names.empty()) throw py::value_error("channels needs at least one name");
  for (const std::string& n : names) {
    if (n.empty()) throw py::value_error("channels has an empty name");
  }
  return names;
}

// compareJson's object, as `crossray diff --json` prints it, with psnr's null (the PSNR of
// identical values, +infinity) read back as math.inf.
py::object compare(const py::handle& a, const py::handle& b, const CompareOptions& options) {
  std::string nameA, nameB;
  const Image imageA = compareOperand(a, "a", nameA);
  const Image imageB = compareOperand(b, "b", nameB);
  std::string json;
  {
    py::gil_scoped_release release;
    json = compareJson(compareImages(imageA, imageB, options), nameA, nameB);
  }
  py::object result = py::module_::import("json").attr("loads")(json);
  const auto fixPsnr = [](py::handle stats) {
    if (stats["psnr"].is_none()) stats["psnr"] = std::numeric_limits<double>::infinity();
  };
  if (result.contains("overall")) {
    fixPsnr(result["overall"]);
    for (const py::handle stats : result["channels"]) fixPsnr(stats);
  }
  return result;
}

}  // namespace
}  // namespace crossray

PYBIND11_MODULE(crossray, m) {
  using namespace crossray;
  using namespace pybind11::literals;
  m.doc() = "crossray's scenes, renders and image comparisons as NumPy arrays (docs/python.md).";

  // InputError: bad input (a scene's file:line:column, a file that cannot be read), as the
  // command's exit code 2. RenderError: a failure while rendering (exit code 3).
  py::register_exception<InputError>(m, "InputError", PyExc_ValueError);
  py::register_exception<RenderError>(m, "RenderError", PyExc_RuntimeError);

  py::class_<PyScene>(m, "Scene", "A loaded scene file (load_scene).")
      .def_readonly("path", &PyScene::path)
      .def_property_readonly("width", [](const PyScene& s) { return s.desc.film.width; })
      .def_property_readonly("height", [](const PyScene& s) { return s.desc.film.height; })
      .def_property_readonly("spp", [](const PyScene& s) { return s.desc.film.samplesPerPixel; })
      .def_property_readonly("seed", [](const PyScene& s) { return s.desc.film.seed; })
      .def_property_readonly("max_depth", [](const PyScene& s) { return s.desc.settings.maxDepth; })
      .def_property_readonly("shadows", [](const PyScene& s) { return s.desc.settings.shadows; })
      .def_property_readonly("warnings", [](const PyScene& s) { return s.desc.warnings; })
      .def_property_readonly(
          "object_names",
          [](const PyScene& s) {
            std::vector<std::string> names;
            for (const ObjectDesc& o : s.desc.objects) names.push_back(o.name);
            return names;
          },
          "object names by id - 1 (id 0 is the background)")
      .def("__repr__", [](const PyScene& s) {
        return "<crossray.Scene '" + s.path + "' " + std::to_string(s.desc.film.width) + "x" +
               std::to_string(s.desc.film.height) + ">";
      });

  py::class_<PyRender>(m, "Render", "A frame rendered by trace() or raster().")
      .def_readonly("pipeline", &PyRender::pipeline)
      .def_readonly("beauty", &PyRender::beauty, "(H, W, 4) float32 RGBA, premultiplied")
      .def_readonly("depth", &PyRender::depth, "(H, W) float32 hit distance, inf on a miss")
      .def_readonly("normal", &PyRender::normal, "(H, W, 3) float32 world shading normal")
      .def_readonly("albedo", &PyRender::albedo, "(H, W, 3) float32 diffuse colour")
      .def_readonly("id", &PyRender::id, "(H, W) uint32, 1 + object index, 0 on a miss")
      .def_readonly("warnings", &PyRender::warnings)
      .def_readonly("stats", &PyRender::stats)
      .def_property_readonly("width", [](const PyRender& r) { return r.beauty.shape(1); })
      .def_property_readonly("height", [](const PyRender& r) { return r.beauty.shape(0); })
      .def("__repr__", [](const PyRender& r) {
        return "<crossray.Render " + r.pipeline + " " + std::to_string(r.beauty.shape(1)) + "x" +
               std::to_string(r.beauty.shape(0)) + ">";
      });

  py::class_<PyImage>(m, "Image", "An image file read by read_image().")
      .def_readonly("path", &PyImage::path)
      .def_property_readonly("width", [](const PyImage& i) { return i.image.width(); })
      .def_property_readonly("height", [](const PyImage& i) { return i.image.height(); })
      .def_property_readonly("channels",
                             [](const PyImage& i) {
                               std::vector<std::string> names;
                               for (const ImageChannel& c : i.image.channels())
                                 names.push_back(c.name);
                               return names;
                             })
      .def_property_readonly("attributes",
                             [](const PyImage& i) {
                               py::dict d;
                               for (const Attribute& a : i.image.attributes)
                                 d[py::str(a.name)] = attributeValue(a.value);
                               return d;
                             })
      .def(
          "channel",
          [](const PyImage& i, const std::string& name) { return channelArray(i.image, name); },
          "name"_a, "one channel as an (H, W) float32 array")
      .def(
          "layer",
          [](const PyImage& i, const std::vector<std::string>& names) {
            for (const std::string& n : names) {
              if (i.image.findChannel(n) == nullptr)
                throw py::key_error("the image has no channel '" + n + "'");
            }
            return layerArray(i.image, names);
          },
          "names"_a, "the channels `names` as one (H, W, len(names)) float32 array")
      .def_property_readonly(
          "beauty",
          [](const PyImage& i) { return layerArray(i.image, namesOf(beautyChannelNames())); })
      .def_property_readonly("depth",
                             [](const PyImage& i) -> py::object {
                               if (i.image.findChannel("Z") == nullptr) return py::none();
                               return channelArray(i.image, "Z");
                             })
      .def_property_readonly("normal",
                             [](const PyImage& i) {
                               return layerArray(i.image, namesOf(aovChannelNames(Aov::Normal)));
                             })
      .def_property_readonly("albedo",
                             [](const PyImage& i) {
                               return layerArray(i.image, namesOf(aovChannelNames(Aov::Albedo)));
                             })
      .def_property_readonly("id",
                             [](const PyImage& i) -> py::object {
                               if (!i.image.hasAov(Aov::ObjectId)) return py::none();
                               py::array_t<std::uint32_t> ids(
                                   {py::ssize_t(i.image.height()), py::ssize_t(i.image.width())});
                               std::uint32_t* out = ids.mutable_data();
                               for (int y = 0; y < i.image.height(); ++y) {
                                 for (int x = 0; x < i.image.width(); ++x)
                                   *out++ = i.image.objectId(x, y);
                               }
                               return ids;
                             })
      .def("__repr__", [](const PyImage& i) {
        return "<crossray.Image '" + i.path + "' " + std::to_string(i.image.width()) + "x" +
               std::to_string(i.image.height()) + ", " + std::to_string(i.image.channels().size()) +
               " channels>";
      });

  m.def(
      "load_scene",
      [](const py::object& path, std::optional<int> gltfScene, std::optional<std::string> camera,
         const std::vector<std::string>& defines) {
        return loadScenePath(pathText(path, "path"), gltfScene, camera, defines);
      },
      "path"_a, py::kw_only(), "gltf_scene"_a = py::none(), "camera"_a = py::none(),
      "defines"_a = std::vector<std::string>{},
      "Loads a YAML scene file or a .gltf/.glb file, as `crossray trace` does; defines are "
      "`-D key.path=value` overrides, camera is `--camera`.");

  m.def(
      "trace",
      [](const py::object& scene, std::optional<int> width, std::optional<int> height,
         std::optional<int> spp, std::optional<std::uint64_t> seed, std::optional<int> maxDepth,
         std::optional<bool> shadows, int threads, int tileSize, bool strict) {
        return trace(scene, Overrides{width, height, spp, maxDepth, seed, shadows, threads},
                     tileSize, strict);
      },
      "scene"_a, py::kw_only(), "width"_a = py::none(), "height"_a = py::none(),
      "spp"_a = py::none(), "seed"_a = py::none(), "max_depth"_a = py::none(),
      "shadows"_a = py::none(), "threads"_a = 0, "tile_size"_a = 32, "strict"_a = false,
      "Renders a PyScene (or a scene file) with the Whitted ray tracer, as `crossray trace`.");

  m.def(
      "raster",
      [](const py::object& scene, std::optional<int> width, std::optional<int> height,
         std::optional<int> spp, std::optional<int> maxDepth, std::optional<bool> shadows,
         int threads, std::optional<int> tessellation, int shadowMapSize, bool strict) {
        return raster(scene, Overrides{width, height, spp, maxDepth, {}, shadows, threads},
                      tessellation, shadowMapSize, strict);
      },
      "scene"_a, py::kw_only(), "width"_a = py::none(), "height"_a = py::none(),
      "spp"_a = py::none(), "max_depth"_a = py::none(), "shadows"_a = py::none(), "threads"_a = 0,
      "tessellation"_a = py::none(), "shadow_map_size"_a = 2048, "strict"_a = false,
      "Renders a PyScene (or a scene file) through OpenGL on OSMesa, as `crossray raster`.");

  m.def(
      "read_image",
      [](const py::object& path) {
        PyImage image{{}, pathText(path, "path")};
        py::gil_scoped_release release;
        image.image = readImage(image.path);
        return image;
      },
      "path"_a, "Reads an image file (any format `crossray diff` reads) as float channels.");

  const double inf = std::numeric_limits<double>::infinity();
  m.def(
      "compare",
      [](const py::handle& a, const py::handle& b, double fail, double failRelative,
         double failPercent, double hardFail, std::uint64_t allowFailures, double warn,
         double warnRelative, double warnPercent, double hardWarn, const py::object& channels) {
        CompareOptions o;
        o.fail = threshold("fail", fail);
        o.failRelative = threshold("failrelative", failRelative);
        o.failPercent = threshold("failpercent", failPercent);
        o.hardFail = threshold("hardfail", hardFail);
        o.allowFailures = allowFailures;
        o.warn = threshold("warn", warn);
        o.warnRelative = threshold("warnrelative", warnRelative);
        o.warnPercent = threshold("warnpercent", warnPercent);
        o.hardWarn = threshold("hardwarn", hardWarn);
        o.channels = channelList(channels);
        return compare(a, b, o);
      },
      "a"_a, "b"_a, py::kw_only(), "fail"_a = CompareOptions{}.fail,
      "failrelative"_a = CompareOptions{}.failRelative,
      "failpercent"_a = CompareOptions{}.failPercent, "hardfail"_a = inf,
      "allowfailures"_a = CompareOptions{}.allowFailures, "warn"_a = CompareOptions{}.warn,
      "warnrelative"_a = CompareOptions{}.warnRelative,
      "warnpercent"_a = CompareOptions{}.warnPercent, "hardwarn"_a = inf, "channels"_a = py::none(),
      "Compares image b against image a as `crossray diff --json` does; returns its object.");
}
