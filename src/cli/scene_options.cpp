#include "cli/scene_options.hpp"

#include <charconv>
#include <cmath>

namespace crossray::cli {

namespace {

const char* const kViewOptions[] = {"eye", "look-at", "up", "fov"};

// X,Y,Z: three finite numbers.
Vec3 parseVector(const std::string& command, const std::string& option, const std::string& text) {
  Vec3 v(0.0);
  std::size_t start = 0;
  for (int k = 0; k < 3; ++k) {
    const std::size_t comma = text.find(',', start);
    if ((comma == std::string::npos) != (k == 2)) break;
    const std::size_t end = comma == std::string::npos ? text.size() : comma;
    double x = 0.0;
    const auto [stop, ec] = std::from_chars(text.data() + start, text.data() + end, x);
    if (ec != std::errc() || stop != text.data() + end || !std::isfinite(x)) break;
    v[k] = x;
    if (k == 2) return v;
    start = end + 1;
  }
  throw UsageError(command + ": --" + option + " must be three numbers X,Y,Z, got '" + text + "'");
}

}  // namespace

std::vector<OptionSpec> sceneOptions() {
  return {
      {"define", "KEY.PATH=VALUE",
       "override a value of the scene file: -D film.width=320, -D objects.2.radius=0.5,\n"
       "-D materials.red.diffuse=[1, 0, 0] (the value is YAML; docs/scene-format.md)",
       true},
      {"gltf-scene", "N", "for a .gltf/.glb file: use its scene N (default: the file's)"},
      {"camera", "NAME|INDEX|auto",
       "for a .gltf/.glb file: the camera to use, by index or name (a camera's or its "
       "node's);\nauto (the default): the scene's camera node of the lowest index"},
      {"eye", "X,Y,Z",
       "for a .gltf/.glb file: view from this point instead of its cameras (with --look-at);\n"
       "the film keeps the size the file gives"},
      {"look-at", "X,Y,Z", "with --eye: the point looked at"},
      {"up", "X,Y,Z", "with --eye: which way is up (default 0,1,0)"},
      {"fov", "DEG", "with --eye: the vertical field of view in degrees (default 45)"},
      {"gltf-brdf", "gltf|book",
       "for a .gltf/.glb file: the BRDF of its materials: gltf (the default), the glTF\n"
       "specification's as glTF viewers show it; book, mapped to the book's Cook-Torrance"},
  };
}

SceneRequest sceneRequest(const std::string& command, const Args& args, const std::string& path) {
  SceneRequest r;
  r.path = path;
  const bool gltf = isGltfPath(path);
  for (const char* name : {"gltf-scene", "camera", "eye", "look-at", "up", "fov"}) {
    if (args.has(name) && !gltf) {
      throw UsageError(command + ": --" + name +
                       " applies only to .gltf and .glb files (a YAML scene's camera: -D "
                       "camera.eye=[x, y, z] and the like)");
    }
  }
  if (args.has("gltf-brdf") && !gltf) {
    throw UsageError(command +
                     ": --gltf-brdf applies only to .gltf and .glb files (in a YAML scene the "
                     "gltf object's metallic_roughness_brdf key chooses)");
  }
  if (args.has("camera") && args.has("eye"))
    throw UsageError(command + ": give either --camera or --eye, not both");
  if (args.has("eye") != args.has("look-at"))
    throw UsageError(command + ": --eye and --look-at go together");
  for (const char* name : kViewOptions) {
    if (args.has(name) && !args.has("eye"))
      throw UsageError(command + ": --" + name + " needs --eye and --look-at");
  }
  if (gltf &&
      (args.has("gltf-scene") || args.has("camera") || args.has("eye") || args.has("gltf-brdf"))) {
    GltfOptions o;
    if (const auto brdf = args.value("gltf-brdf")) {
      if (*brdf == "book") {
        o.metallicRoughnessBrdf = MetallicRoughnessBrdf::Book;
      } else if (*brdf != "gltf") {
        throw UsageError(command + ": --gltf-brdf must be gltf or book, got '" + *brdf + "'");
      }
    }
    o.scene = args.intValue("gltf-scene", 0, 1 << 30).value_or(-1);
    o.camera = args.value("camera").value_or("");
    if (args.has("eye")) {
      GltfView view;
      view.eye = parseVector(command, "eye", *args.value("eye"));
      view.lookAt = parseVector(command, "look-at", *args.value("look-at"));
      if (const auto up = args.value("up")) view.up = parseVector(command, "up", *up);
      if (const auto fov = args.value("fov")) {
        double degrees = 0.0;
        const auto [end, ec] = std::from_chars(fov->data(), fov->data() + fov->size(), degrees);
        if (ec != std::errc() || end != fov->data() + fov->size() ||
            !(degrees > 0.0 && degrees < 180.0)) {
          throw UsageError(command + ": --fov must be in (0, 180) degrees, got '" + *fov + "'");
        }
        view.verticalFov = degrees * kPi / 180.0;
      }
      o.view = view;
    }
    r.gltf = o;
  }
  for (const std::string& text : args.values("define"))
    r.overrides.push_back(parseSceneOverride(text));
  return r;
}

SceneDesc loadRequestedScene(const SceneRequest& request) {
  if (request.gltf && request.overrides.empty()) return loadGltfScene(request.path, *request.gltf);
  return loadScene(request.path, request.overrides);  // with overrides, a glTF file is refused
}

std::optional<Attribute> overridesAttribute(const SceneRequest& request) {
  if (request.overrides.empty()) return std::nullopt;
  std::string lines;
  for (const SceneOverride& o : request.overrides) lines += (lines.empty() ? "" : "\n") + o.text;
  return Attribute{"overrides", lines};
}

}  // namespace crossray::cli
