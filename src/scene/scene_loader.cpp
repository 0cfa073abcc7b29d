#include "scene/scene_loader.hpp"

#include <charconv>
#include <cmath>
#include <deque>
#include <filesystem>
#include <limits>
#include <map>
#include <memory>
#include <set>
#include <sstream>

#include "input/file_read.hpp"
#include "math/errors.hpp"
#include "math/suggestions.hpp"
#include "scene/camera.hpp"
#include "scene/gltf_loader.hpp"
#include "scene/shape_factory.hpp"
#include "scene/transform_reader.hpp"
#include "scene/yaml_value.hpp"

#include <yaml-cpp/eventhandler.h>
#include <yaml-cpp/parser.h>

namespace crossray {

namespace {

namespace fs = std::filesystem;
using scene_detail::fail;
using scene_detail::Fields;
using scene_detail::FileContext;
using scene_detail::Value;

// A setting with where it was given; files loaded later override earlier ones key by key.
template <class T>
struct Setting {
  T value{};
  SourceLocation where;
  bool set = false;

  void assign(T v, const Value& from) {
    value = std::move(v);
    where = from.location();
    set = true;
  }
  void clear() { set = false; }
};

struct CameraSettings {
  Setting<Projection> projection;
  Setting<Vec3> eye, lookAt, up;
  Setting<double> horizontalFov, verticalFov;  // degrees; at most one is set
  Setting<double> orthoWidth, nearPlane, farPlane;
  SourceLocation section;
};

struct Reference {
  std::string name;  // empty: not given
  SourceLocation where;
};

// camera.medium: the objects the eye is inside, outermost first (a file's list replaces an
// earlier file's).
using MediumNames = std::vector<Reference>;

struct PendingObject {
  ObjectDesc desc;
  Reference material;
  Reference instance;
  std::optional<std::uint32_t> materialIndex;  // set: the object came with its material (glTF)
};

struct Definition {
  scene_detail::Geometry geometry;
  SourceLocation where;
};

std::string chain(const std::vector<std::string>& files, const std::string& last) {
  std::string out;
  for (const std::string& f : files) out += f + " -> ";
  return out + last;
}

std::string canonicalKey(const std::string& path) {
  std::error_code ec;
  const fs::path canonical = fs::weakly_canonical(path, ec);
  if (!ec) return canonical.string();
  return fs::absolute(path, ec).lexically_normal().string();
}

// Degrees in (0, 180), for both fields of view.
double fieldOfView(const Value& v) {
  const double degrees = v.number();
  if (!(degrees > 0.0 && degrees < 180.0)) {
    v.fail("must be in (0, 180) degrees, got " + v.node().Scalar());
  }
  return degrees;
}

std::string itemCount(std::size_t n) { return n == 1 ? "1 item" : std::to_string(n) + " items"; }

// The item of `list` (reported as `shown`) a path step names: its index, or the one item
// whose `name` is the step.
std::size_t itemIndex(const YAML::Node& list, const std::string& step, const std::string& shown,
                      const SourceLocation& where) {
  const std::size_t n = list.size();
  if (step.find_first_not_of("0123456789") == std::string::npos) {
    std::size_t index = 0;
    const auto [end, ec] = std::from_chars(step.data(), step.data() + step.size(), index);
    if (ec != std::errc() || end != step.data() + step.size() || index >= n) {
      fail(where, "'" + shown + "' has " + itemCount(n) + ", so there is no item " + step +
                      (n ? " (indices 0 to " + std::to_string(n - 1) + ")" : ""));
    }
    return index;
  }
  std::vector<std::size_t> matches;
  std::vector<std::string> names;
  for (std::size_t i = 0; i < n; ++i) {
    const YAML::Node item = list[i];
    if (!item.IsMap() || !item["name"] || !item["name"].IsScalar()) continue;
    names.push_back(item["name"].Scalar());
    if (names.back() == step) matches.push_back(i);
  }
  if (matches.size() == 1) return matches[0];
  if (matches.size() > 1) {
    fail(where, "items " + std::to_string(matches[0]) + " and " + std::to_string(matches[1]) +
                    " of '" + shown + "' are both named '" + step + "'; give an index instead");
  }
  fail(where,
       "no item of '" + shown + "' is named '" + step + "'" +
           (names.empty() ? "; its items have no names, give an index" : didYouMean(step, names)));
}

class Loader {
 public:
  explicit Loader(const std::vector<SceneOverride>& overrides) : overrides_(overrides) {}

  SceneDesc load(const std::string& path, const std::string& text) {
    stack_.push_back(path);
    stackKeys_.push_back(canonicalKey(path));
    loaded_.insert(stackKeys_.back());
    scene_.inputFiles.push_back(path);
    loadText(path, text, 0);
    return finish(path);
  }

 private:
  void loadText(const std::string& path, const std::string& text, int depth) {
    totalBytes_ += text.size();
    budget_.limit =
        scene_detail::kBaseValueBudget + scene_detail::kValueBudgetPerByte * totalBytes_;
    files_.push_back({path, fs::path(path).parent_path(), &budget_});
    FileContext& file = files_.back();
    YAML::Node document;
    try {
      checkOneDocument(text, file);
      document = YAML::Load(text);
    } catch (const YAML::Exception& e) {
      fail(scene_detail::locate(file, e.mark), "YAML syntax error: " + e.msg);
    }
    if (depth == 0 && !overrides_.empty()) {
      file.overrides = &overrideNodes_;
      applyOverrides(document, file);
    }
    if (!document || document.IsNull()) return;  // an empty scene
    try {
      sections(Value(document, path, YAML::Mark(), file), depth);
    } catch (const YAML::Exception& e) {
      // Only the parser should throw these; if a node access ever does, it is still bad input.
      fail(scene_detail::locate(file, e.mark), "YAML error: " + e.msg);
    }
  }

  // Each override in order, so a later one wins: the value replaces what the path names, and a
  // missing map key (and any map on the way to it) is added.
  void applyOverrides(YAML::Node& root, const FileContext& file) {
    if (!root.IsDefined() || root.IsNull()) root.reset(YAML::Node(YAML::NodeType::Map));
    for (const SceneOverride& o : overrides_) {
      files_.push_back({overrideLocation(o), file.dir, &budget_, &overrideNodes_, true});
      const FileContext& at = files_.back();
      const SourceLocation where{at.path, 0, 0};
      if (!root.IsMap()) {
        fail(where, "the scene file holds " +
                        Value(root, file.path, YAML::Mark(), file).describe() +
                        ", not a map of keys");
      }
      YAML::Node value;
      try {
        value = YAML::Load(o.value);
      } catch (const YAML::Exception& e) {
        fail(where, "YAML syntax error in the value: " + e.msg);
      }
      if (!value.IsDefined() || value.IsNull()) value.reset(YAML::Node(YAML::NodeType::Null));
      // Handles are moved with reset(): assigning a YAML::Node replaces the node it refers to.
      YAML::Node node;
      node.reset(root);
      std::string shown;  // the path so far, as messages name values: objects[2].radius
      for (std::size_t i = 0; i < o.path.size(); ++i) {
        const std::string& step = o.path[i];
        const bool last = i + 1 == o.path.size();
        const YAML::Node& view = node;  // const lookups add no keys
        if (node.IsSequence()) {
          const std::size_t index = itemIndex(view, step, shown, where);
          shown += "[" + std::to_string(index) + "]";
          if (last) {
            node[index] = value;
            break;
          }
          const YAML::Node child = view[index];
          node.reset(child);
        } else if (node.IsMap() || node.IsNull()) {
          shown += (shown.empty() ? "" : ".") + step;
          if (last) {
            if (view[step]) node.remove(step);
            node[step] = value;  // a fresh node: an alias of the old value keeps its own
            break;
          }
          if (!view[step]) node[step] = YAML::Node(YAML::NodeType::Map);
          const YAML::Node child = view[step];
          node.reset(child);
        } else {
          fail(where, "'" + shown + "' is " + Value(node, shown, YAML::Mark(), file).describe() +
                          ", which has no key or item '" + step + "'");
        }
      }
      overrideNodes_.push_back({value, &at});
    }
  }

  // The text must hold at most one YAML document. yaml-cpp 0.7's LoadAll cannot be used to
  // find out: on text its parser cannot consume (a lone ',', a comma after the closing brace of
  // a JSON scene) every call yields another empty document at the same place, and LoadAll
  // allocates them until memory runs out (yaml-cpp issue 1040). Two calls of the parser tell
  // a second document from such text: a second document starts with its "---".
  void checkOneDocument(const std::string& text, const FileContext& file) {
    struct DocumentStarts : YAML::EventHandler {
      std::vector<YAML::Mark> marks;
      void OnDocumentStart(const YAML::Mark& mark) override { marks.push_back(mark); }
      void OnDocumentEnd() override {}
      void OnNull(const YAML::Mark&, YAML::anchor_t) override {}
      void OnAlias(const YAML::Mark&, YAML::anchor_t) override {}
      void OnScalar(const YAML::Mark&, const std::string&, YAML::anchor_t,
                    const std::string&) override {}
      void OnSequenceStart(const YAML::Mark&, const std::string&, YAML::anchor_t,
                           YAML::EmitterStyle::value) override {}
      void OnSequenceEnd() override {}
      void OnMapStart(const YAML::Mark&, const std::string&, YAML::anchor_t,
                      YAML::EmitterStyle::value) override {}
      void OnMapEnd() override {}
    } starts;
    std::istringstream in(text);
    YAML::Parser parser(in);
    if (!parser.HandleNextDocument(starts) || !parser.HandleNextDocument(starts)) return;
    const YAML::Mark second = starts.marks.size() > 1 ? starts.marks[1] : YAML::Mark();
    const std::size_t at = second.pos >= 0 ? std::size_t(second.pos) : 0;
    if (text.compare(at, 3, "---") == 0) {
      fail(scene_detail::locate(file, second),
           "a scene file holds one YAML document; this is a second one");
    }
    std::string unexpected = at < text.size() ? text.substr(at, 1) : "end of file";
    fail(scene_detail::locate(file, second),
         "YAML syntax error: unexpected '" + unexpected + "' after the end of the document");
  }

  // Includes first, so that this file's own settings override theirs.
  void sections(const Value& root, int depth) {
    Fields f(root, "the scene file");
    if (auto v = f.get("include")) includes(*v, depth);
    if (auto v = f.get("camera")) camera(*v);
    if (auto v = f.get("film")) film(*v);
    if (auto v = f.get("render")) render(*v);
    if (auto v = f.get("ambient")) ambient_.assign(v->color(), *v);
    if (auto v = f.get("lights")) lights(*v);
    if (auto v = f.get("environment")) environment(*v);
    if (auto v = f.get("materials")) materials(*v);
    if (auto v = f.get("definitions")) definitions(*v);
    if (auto v = f.get("objects")) objects(*v);
    f.finish();
  }

  void includes(const Value& v, int depth) {
    if (v.isNull()) return;  // "include:" with nothing after it
    std::vector<Value> entries;
    if (v.isScalar()) {
      entries.push_back(v);
    } else if (v.isSequence()) {
      entries = v.elements();
    } else {
      v.fail("must be a file name or a list of file names, got " + v.describe());
    }
    for (const Value& entry : entries) {
      fs::path target(entry.string());
      if (target.is_relative()) target = entry.file().dir / target;
      const std::string shown = target.lexically_normal().string();
      const std::string key = canonicalKey(shown);
      for (const std::string& open : stackKeys_) {
        if (open == key) entry.fail("closes an include cycle: " + chain(stack_, shown));
      }
      if (loaded_.count(key)) continue;  // each file is loaded once (a diamond is fine)
      if (depth + 1 > kMaxIncludeDepth) {
        entry.fail("nests includes deeper than " + std::to_string(kMaxIncludeDepth) + ": " +
                   chain(stack_, shown));
      }
      std::string text;
      try {
        text = readFileLimited(shown, kMaxSceneFileBytes, "scene file");
      } catch (const InputError& e) { entry.fail(std::string("cannot be included: ") + e.what()); }
      if (totalBytes_ + text.size() > kMaxSceneTotalBytes) {
        entry.fail("brings the scene's YAML to more than " + std::to_string(kMaxSceneTotalBytes) +
                   " bytes; put big meshes in OBJ or PLY files");
      }
      loaded_.insert(key);
      scene_.inputFiles.push_back(shown);
      stack_.push_back(shown);
      stackKeys_.push_back(key);
      loadText(shown, text, depth + 1);
      stack_.pop_back();
      stackKeys_.pop_back();
    }
  }

  void camera(const Value& v) {
    Fields f(v, "camera");
    camera_.section = f.location();
    if (auto x = f.get("projection")) {
      camera_.projection.assign(x->choice<Projection>({{"perspective", Projection::Perspective},
                                                       {"orthographic", Projection::Orthographic}}),
                                *x);
    }
    if (auto x = f.get("eye")) camera_.eye.assign(x->vec3(), *x);
    if (auto x = f.get("look_at")) camera_.lookAt.assign(x->vec3(), *x);
    if (auto x = f.get("up")) camera_.up.assign(x->vec3(), *x);
    const auto horizontal = f.get("horizontal_fov");
    const auto vertical = f.get("vertical_fov");
    if (horizontal && vertical) {
      fail(vertical->location(),
           "'vertical_fov' and 'horizontal_fov' are both given; the "
           "camera takes one of them");
    }
    // Either one replaces whichever an earlier file gave.
    if (horizontal) {
      camera_.horizontalFov.assign(fieldOfView(*horizontal), *horizontal);
      camera_.verticalFov.clear();
    }
    if (vertical) {
      camera_.verticalFov.assign(fieldOfView(*vertical), *vertical);
      camera_.horizontalFov.clear();
    }
    if (auto x = f.get("ortho_width")) camera_.orthoWidth.assign(x->positive(), *x);
    if (auto x = f.get("near")) camera_.nearPlane.assign(x->positive(), *x);
    if (auto x = f.get("far")) camera_.farPlane.assign(x->positive(), *x);
    if (auto x = f.get("medium")) {
      std::vector<Value> names;
      if (x->isScalar()) {
        names.push_back(*x);
      } else if (x->isSequence()) {
        names = x->elements();
      } else {
        x->fail("must be an object's name or a list of them, got " + x->describe());
      }
      cameraMedium_.clear();
      for (const Value& name : names) cameraMedium_.push_back({name.string(), name.location()});
    }
    f.finish();
  }

  void film(const Value& v) {
    Fields f(v, "film");
    if (auto x = f.get("width")) width_.assign(int(x->integer(1, kMaxImageSide)), *x);
    if (auto x = f.get("height")) height_.assign(int(x->integer(1, kMaxImageSide)), *x);
    if (auto x = f.get("spp"))
      scene_.film.samplesPerPixel = int(x->integer(1, kMaxSamplesPerPixel));
    if (auto x = f.get("filter"))
      scene_.film.filter = x->choice<PixelFilter>({{"box", PixelFilter::Box}});
    if (auto x = f.get("seed")) scene_.film.seed = x->unsignedInteger();
    f.finish();
  }

  void render(const Value& v) {
    Fields f(v, "render");
    RenderSettings& r = scene_.settings;
    if (auto x = f.get("max_depth")) r.maxDepth = int(x->integer(0, kMaxRecursionDepth));
    if (auto x = f.get("ray_weight_cutoff")) {
      r.rayWeightCutoff = x->nonNegative();
      if (r.rayWeightCutoff > 1.0)
        x->fail("must be in [0, 1], got " + scene_detail::formatNumber(r.rayWeightCutoff));
    }
    r.shadows = f.boolean("shadows", r.shadows);
    if (auto x = f.get("transmissive_shadows")) {
      r.transmissiveShadows = x->choice<TransmissiveShadows>(
          {{"opaque", TransmissiveShadows::Opaque}, {"filtered", TransmissiveShadows::Filtered}});
    }
    if (auto x = f.get("ray_epsilon")) {
      r.rayEpsilon = x->positive();
      if (!(r.rayEpsilon < 1.0)) x->fail("must be less than 1, got " + x->node().Scalar());
    }
    if (auto x = f.get("lambert")) {
      r.lambert = x->choice<LambertNormalization>(
          {{"book", LambertNormalization::Book}, {"normalized", LambertNormalization::Normalized}});
    }
    if (auto x = f.get("torus_roots")) {
      r.torusRoots = x->choice<TorusRoots>(
          {{"closed_form", TorusRoots::ClosedForm}, {"bracketed", TorusRoots::Bracketed}});
    }
    r.background = f.color("background", r.background);
    if (auto x = f.get("tessellation"))
      r.tessellationLevel = int(x->integer(1, kMaxTessellationLevel));
    f.finish();
  }

  void lights(const Value& v) {
    if (v.isNull()) return;
    if (!v.isSequence()) v.fail("must be a list of lights, got " + v.describe());
    for (const Value& item : v.elements()) {
      Fields f(item, "light");
      LightDesc light;
      light.where = f.location();
      const Value type = f.require("type");
      light.type = type.choice<LightType>({{"directional", LightType::Directional},
                                           {"point", LightType::Point},
                                           {"spot", LightType::Spot}});
      if (auto x = f.get("name")) light.name = x->string();
      // The light's colour C0 (7.3-7.5) is colour times intensity.
      const Color color = f.color("color", Color(1.0));
      const double intensity = f.nonNegative("intensity", 1.0);
      light.color = color * intensity;
      const double brightest = std::max({light.color.r, light.color.g, light.color.b});
      if (!(brightest <= kMaxRadiance)) {
        fail(f.location(), "light colour x intensity = " + scene_detail::formatNumber(brightest) +
                               " is more than the largest radiance crossray renders, " +
                               scene_detail::formatNumber(kMaxRadiance));
      }
      const bool positioned = light.type != LightType::Directional;
      const bool aimed = light.type != LightType::Point;
      if (aimed) {
        // Directional: the direction the light travels; spot: the beam axis R (7.4).
        light.direction = unitLightDirection(f.require("direction").direction());
      }
      if (positioned) {
        light.position = f.require("position").vec3();
        if (auto x = f.get("attenuation")) {
          const Vec3 k = x->vec3();  // [kc, kl, kq] of (7.3)
          if (!(k.x >= 0.0 && k.y >= 0.0 && k.z >= 0.0) || !(k.x + k.y + k.z > 0.0)) {
            x->fail("must be [kc, kl, kq] with no negative entry and not all zero, got [" +
                    scene_detail::formatNumber(k.x) + ", " + scene_detail::formatNumber(k.y) +
                    ", " + scene_detail::formatNumber(k.z) + "]");
          }
          light.attenuation = k;
        }
      }
      if (light.type == LightType::Spot) spotFalloff(f, light);
      const std::string typeName = type.string();
      f.finish([&](const std::string& key) -> std::string {
        const bool needsPosition = key == "position" || key == "attenuation";
        const bool spotOnly =
            key == "spot_exponent" || key == "inner_cone_angle" || key == "outer_cone_angle";
        if (needsPosition || key == "direction" || spotOnly) {
          return "does not apply to " + typeName + " lights";
        }
        return "";
      });
      scene_.lights.push_back(light);
    }
  }

  // The book's cos^p (7.4) by default; a cone (inner_cone_angle and outer_cone_angle, degrees
  // from the axis) takes KHR_lights_punctual's falloff instead of the exponent.
  static void spotFalloff(Fields& f, LightDesc& light) {
    const auto inner = f.get("inner_cone_angle");
    const auto outer = f.get("outer_cone_angle");
    if (!inner && !outer) {
      light.spotExponent = f.nonNegative("spot_exponent", 1.0);
      return;
    }
    if (!inner || !outer) {
      const Value& given = inner ? *inner : *outer;
      given.fail(std::string("needs '") + (inner ? "outer_cone_angle" : "inner_cone_angle") +
                 "' too: a spot cone has both angles");
    }
    if (f.has("spot_exponent")) {
      fail(f.keyLocation("spot_exponent"),
           "'spot_exponent' and a cone ('inner_cone_angle', 'outer_cone_angle') are both "
           "given; the cone replaces the exponent");
    }
    const double innerDegrees = inner->inRange(0.0, 90.0);
    const double outerDegrees = outer->inRange(0.0, 90.0);
    if (!(innerDegrees < outerDegrees)) {
      outer->fail("(" + outer->node().Scalar() + ") must be greater than 'inner_cone_angle' (" +
                  inner->node().Scalar() + ")");
    }
    light.spotFalloff = SpotFalloff::Cone;
    light.innerConeAngle = innerDegrees * kPi / 180.0;
    light.outerConeAngle = outerDegrees * kPi / 180.0;
  }

  // An image file named in a scene file, relative to that file's folder.
  static TextureSource textureSource(const Value& file) {
    std::filesystem::path path(file.string());
    if (path.is_relative()) path = file.file().dir / path;
    TextureSource s;
    s.path = path.lexically_normal().string();
    s.label = s.path;
    return s;
  }

  // A map: a file name, or {file, encoding, wrap, uv_scale, uv_offset, uv_rotation}.
  std::optional<TextureBinding> textureMap(Fields& material, std::string_view key,
                                           TextureEncoding encoding) {
    auto v = material.get(key);
    if (!v) return std::nullopt;
    TextureBinding b;
    b.encoding = encoding;
    b.where = v->location().str();
    if (v->isScalar()) {
      b.source = textureSource(*v);
      return b;
    }
    Fields f(*v, std::string(key));
    if (auto x = f.get("file"))
      b.source = textureSource(*x);
    else
      fail(f.location(), std::string(key) + " needs the key 'file'");
    if (auto x = f.get("encoding")) {
      b.encoding = x->choice<TextureEncoding>(
          {{"srgb", TextureEncoding::SRGB}, {"linear", TextureEncoding::Linear}});
    }
    if (auto x = f.get("wrap")) {
      const auto wrap = [](const Value& w) {
        return w.choice<TextureWrap>({{"repeat", TextureWrap::Repeat},
                                      {"clamp", TextureWrap::ClampToEdge},
                                      {"mirror", TextureWrap::MirroredRepeat}});
      };
      if (x->isSequence()) {
        if (x->node().size() != 2) x->fail("must be a wrap mode or [s, t], got " + x->describe());
        const std::vector<Value> e = x->elements();
        b.wrapS = wrap(e[0]);
        b.wrapT = wrap(e[1]);
      } else {
        b.wrapS = b.wrapT = wrap(*x);
      }
    }
    const auto pair = [](const Value& x) {
      if (x.isScalar()) return Vec2(x.number());
      if (!x.isSequence() || x.node().size() != 2)
        x.fail("must be a number or [s, t], got " + x.describe());
      const std::vector<Value> e = x.elements();
      return Vec2(e[0].number(), e[1].number());
    };
    if (auto x = f.get("uv_scale")) b.scale = pair(*x);
    if (auto x = f.get("uv_offset")) b.offset = pair(*x);
    if (auto x = f.get("uv_rotation")) b.rotation = x->number() * kPi / 180.0;
    f.finish();
    return b;
  }

  // environment: {equirect: file} or {cube: [+x, -x, +y, -y, +z, -z]}, intensity, transform.
  void environment(const Value& v) {
    Fields f(v, "environment");
    EnvironmentDesc e;
    e.where = v.location().str();
    auto equirect = f.get("equirect");
    auto cube = f.get("cube");
    if (equirect && cube)
      fail(cube->location(), "environment has either 'equirect' or 'cube', not both");
    if (!equirect && !cube)
      fail(f.location(), "environment needs 'equirect' (one image) or 'cube' (six images)");
    if (equirect) e.equirect = textureSource(*equirect);
    if (cube) {
      if (!cube->isSequence() || cube->node().size() != 6) {
        cube->fail("must list six images, +x -x +y -y +z -z, got " + cube->describe());
      }
      for (const Value& face : cube->elements()) e.cubeFaces.push_back(textureSource(face));
    }
    if (auto x = f.get("intensity")) {
      e.intensity = x->nonNegative();
      if (!(e.intensity <= kMaxRadiance)) {
        x->fail("must be at most " + scene_detail::formatNumber(kMaxRadiance) +
                " (the largest radiance crossray renders), got " +
                scene_detail::formatNumber(e.intensity));
      }
    }
    if (auto x = f.get("transform"))
      e.worldToEnvironment = scene_detail::readTransform(*x).inverted();
    f.finish();
    scene_.environment = e;
  }

  void materials(const Value& v) {
    if (v.isNull()) return;
    if (!v.isMap()) v.fail("must be a map from material names to materials, got " + v.describe());
    for (auto it = v.node().begin(); it != v.node().end(); ++it) {
      const Value nameValue(it->first, "materials", v.node().Mark(), v.file());
      const std::string name = nameValue.string();
      const SourceLocation where = nameValue.location();
      if (const auto previous = materialIndex_.find(name); previous != materialIndex_.end()) {
        fail(where, "material '" + name + "' is defined twice (first at " +
                        scene_.materials[previous->second].where.str() + ")");
      }
      Fields f(Value(it->second, name, it->first.Mark(), v.file()), "material '" + name + "'");
      MaterialDesc m;
      m.name = name;
      m.where = where;
      if (auto x = f.get("model")) {
        m.model = x->choice<BrdfModel>({{"blinn_phong", BrdfModel::BlinnPhong},
                                        {"phong", BrdfModel::Phong},
                                        {"cook_torrance", BrdfModel::CookTorrance}});
      }
      m.diffuse = f.color("diffuse", m.diffuse, 1.0);
      m.specular = f.color("specular", m.specular, 1.0);
      m.emission = f.color("emission", m.emission);
      m.mirror = f.color("mirror", m.mirror, 1.0);
      m.transmission = f.color("transmission", m.transmission, 1.0);
      m.ior = f.positive("ior", m.ior);
      // Blinn-Phong and Phong share their parameters (7.7, 7.8).
      const bool phong = m.model == BrdfModel::BlinnPhong || m.model == BrdfModel::Phong;
      const std::string modelName = m.model == BrdfModel::Phong ? "phong" : "blinn_phong";
      if (phong) {
        m.shininess = f.nonNegative("shininess", m.shininess);
      } else {
        if (auto x = f.get("roughness")) {
          if (x->isSequence()) {
            // Anisotropic Beckmann (7.72): [m_x, m_y].
            if (x->node().size() != 2)
              x->fail("must be a number or [m_x, m_y], got " + x->describe());
            const std::vector<Value> e = x->elements();
            m.roughnessX = e[0].positive();
            m.roughnessY = e[1].positive();
          } else {
            m.roughnessX = m.roughnessY = x->positive();  // isotropic (7.71)
          }
        }
        if (auto x = f.get("diffuse_fraction"))
          m.diffuseFraction = x->inRange(0.0, 1.0);  // k (7.53)
      }
      // Maps (docs/scene-format.md, "Textures"): colour maps are sRGB-encoded by default.
      m.diffuseMap = textureMap(f, "diffuse_map", TextureEncoding::SRGB);
      m.glossMap = textureMap(f, "gloss_map", TextureEncoding::SRGB);
      m.emissionMap = textureMap(f, "emission_map", TextureEncoding::SRGB);
      m.roughnessMap = textureMap(f, "roughness_map", TextureEncoding::Linear);
      m.occlusionMap = textureMap(f, "occlusion_map", TextureEncoding::Linear);
      if (auto x = f.get("occlusion_strength")) m.occlusionStrength = x->inRange(0.0, 1.0);
      m.normalMap = textureMap(f, "normal_map", TextureEncoding::Linear);
      m.heightMap = textureMap(f, "height_map", TextureEncoding::Linear);
      if (m.normalMap && m.heightMap) {
        fail(f.keyLocation("height_map"),
             "material '" + name + "' has both normal_map and height_map; give one");
      }
      if (auto x = f.get("normal_scale")) m.normalScale = x->number();
      if (auto x = f.get("bump_scale")) m.bumpScale = x->number();  // a of (7.29)
      // glTF's alphaMode (docs/scene-format.md, "Materials"): alpha times the diffuse map's alpha.
      if (auto x = f.get("alpha_mode")) {
        m.alphaMode = x->choice<AlphaMode>({{"opaque", AlphaMode::Opaque},
                                            {"mask", AlphaMode::Mask},
                                            {"blend", AlphaMode::Blend}});
      }
      if (m.alphaMode != AlphaMode::Opaque) {
        if (auto x = f.get("alpha")) m.alpha = x->inRange(0.0, 1.0);
      }
      if (m.alphaMode == AlphaMode::Mask) {
        if (auto x = f.get("alpha_cutoff")) m.alphaCutoff = x->nonNegative();
      }
      f.finish([&](const std::string& key) -> std::string {
        if (key == "alpha" && m.alphaMode == AlphaMode::Opaque)
          return "applies only to alpha_mode mask or blend (this material is opaque)";
        if (key == "alpha_cutoff" && m.alphaMode != AlphaMode::Mask)
          return "applies only to alpha_mode mask";
        if (phong && (key == "roughness" || key == "diffuse_fraction" || key == "roughness_map"))
          return "applies only to model cook_torrance (this material is " + modelName + ")";
        if (!phong && key == "shininess") {
          return "applies only to model blinn_phong or phong (this material is cook_torrance)";
        }
        return "";
      });
      materialIndex_.emplace(name, scene_.materials.size());
      scene_.materials.push_back(m);
    }
  }

  void definitions(const Value& v) {
    if (v.isNull()) return;
    if (!v.isMap()) v.fail("must be a map from names to shapes, got " + v.describe());
    for (auto it = v.node().begin(); it != v.node().end(); ++it) {
      const Value nameValue(it->first, "definitions", v.node().Mark(), v.file());
      const std::string name = nameValue.string();
      const SourceLocation where = nameValue.location();
      if (const auto previous = definitions_.find(name); previous != definitions_.end()) {
        fail(where, "definition '" + name + "' is given twice (first at " +
                        previous->second.where.str() + ")");
      }
      Fields f(Value(it->second, name, it->first.Mark(), v.file()), "definition '" + name + "'");
      const Value shape = f.require("shape");
      Definition d{scene_detail::makeGeometry(shape, f, meshes_), where};
      const std::string shapeName = shape.string();
      f.finish([&](const std::string& key) -> std::string {
        if (key == "material" || key == "transform" || key == "tessellation" || key == "name") {
          return "belongs on the objects that instance a definition, not on the definition";
        }
        return scene_detail::explainShapeKey(shapeName, key);
      });
      definitions_.emplace(name, d);
    }
  }

  void objects(const Value& v) {
    if (v.isNull()) return;
    if (!v.isSequence()) v.fail("must be a list of objects, got " + v.describe());
    for (const Value& item : v.elements()) {
      Fields f(item, "object");
      if (auto g = f.get("gltf")) {
        gltfObjects(*g, f);
        continue;
      }
      PendingObject o;
      o.desc.where = f.location();
      if (auto x = f.get("name")) o.desc.name = x->string();
      const auto shape = f.get("shape");
      const auto instance = f.get("instance");
      if (shape && instance) {
        fail(instance->location(), "an object has either 'shape' or 'instance', not both");
      }
      if (!shape && !instance) fail(f.location(), "object needs the key 'shape' or 'instance'");
      std::string shapeName;
      if (shape) {
        shapeName = shape->string();
        const scene_detail::Geometry g = scene_detail::makeGeometry(*shape, f, meshes_);
        o.desc.shape = g.shape;
        o.desc.mesh = g.mesh;
      } else {
        o.instance = {instance->string(), instance->location()};
      }
      if (auto x = f.get("material")) o.material = {x->string(), x->location()};
      if (auto x = f.get("transform")) o.desc.objectToWorld = scene_detail::readTransform(*x);
      if (auto x = f.get("tessellation")) {
        o.desc.tessellationLevel = int(x->integer(1, kMaxTessellationLevel));
      }
      f.finish([&](const std::string& key) -> std::string {
        if (shape) return scene_detail::explainShapeKey(shapeName, key);
        if (!scene_detail::explainShapeKey("", key).empty()) {
          return "cannot be used with 'instance': the definition '" + o.instance.name +
                 "' gives the geometry";
        }
        return "";
      });
      pending_.push_back(std::move(o));
    }
  }

  // {gltf: file, transform: ..., scene: N, name: ...}: the model's objects and materials
  // under `transform` (after the model's own node transforms); its cameras and lights are
  // not used.
  void gltfObjects(const Value& file, Fields& f) {
    fs::path target(file.string());
    if (target.is_relative()) target = file.file().dir / target;
    GltfOptions options;
    if (auto x = f.get("scene"))
      options.scene = int(x->integer(0, std::numeric_limits<int>::max()));
    Transform placement;
    if (auto x = f.get("transform")) placement = scene_detail::readTransform(*x);
    options.normals = scene_detail::vertexNormalOptions(f);
    if (auto x = f.get("metallic_roughness_brdf")) {
      options.metallicRoughnessBrdf = x->choice<MetallicRoughnessBrdf>(
          {{"book", MetallicRoughnessBrdf::Book}, {"gltf", MetallicRoughnessBrdf::Gltf}});
    }
    std::string name;
    if (auto x = f.get("name")) name = x->string();
    f.finish([](const std::string& key) -> std::string {
      if (key == "shape" || key == "instance" || key == "material" || key == "tessellation") {
        return "does not apply to a gltf object (the model brings its geometry and materials)";
      }
      return "";
    });
    GltfAsset asset;
    try {
      asset = loadGltf(target.lexically_normal().string(), options);
    } catch (const InputError& e) { file.fail(std::string("cannot be loaded: ") + e.what()); }
    const auto base = static_cast<std::uint32_t>(scene_.materials.size());
    scene_.materials.insert(scene_.materials.end(), asset.materials.begin(), asset.materials.end());
    for (ObjectDesc& object : asset.objects) {
      PendingObject o;
      o.desc = std::move(object);
      o.desc.objectToWorld = placement * o.desc.objectToWorld;
      o.desc.material += base;
      o.materialIndex = o.desc.material;
      o.desc.where = f.location();
      if (!name.empty()) o.desc.name = name + "/" + o.desc.name;
      pending_.push_back(std::move(o));
    }
    scene_.warnings.insert(scene_.warnings.end(), asset.warnings.begin(), asset.warnings.end());
    scene_.inputFiles.insert(scene_.inputFiles.end(), asset.inputFiles.begin(),
                             asset.inputFiles.end());
    if (asset.camera || !asset.lights.empty()) {
      scene_.warnings.push_back(file.location().str() +
                                ": the glTF file's camera and lights are not "
                                "used (the scene file gives them)");
    }
  }

  SceneDesc finish(const std::string& path) {
    scene_.sourceFile = path;
    scene_.inputFiles.insert(scene_.inputFiles.end(), meshes_.files().begin(),
                             meshes_.files().end());
    scene_.warnings.insert(scene_.warnings.end(), meshes_.warnings().begin(),
                           meshes_.warnings().end());
    if (ambient_.set) scene_.ambient = ambient_.value;
    if (width_.set) scene_.film.width = width_.value;
    if (height_.set) scene_.film.height = height_.value;
    const long long pixels = static_cast<long long>(scene_.film.width) * scene_.film.height;
    if (pixels > kMaxImagePixels) {
      const SourceLocation where = height_.set ? height_.where : width_.where;
      fail(where, "film 'width' x 'height' = " + std::to_string(scene_.film.width) + " x " +
                      std::to_string(scene_.film.height) + " = " + std::to_string(pixels) +
                      " pixels, more than the limit of " + std::to_string(kMaxImagePixels));
    }
    finishCamera();
    resolveObjects();
    resolveCameraMedium();
    applyTorusRoots();
    return std::move(scene_);
  }

  void finishCamera() {
    CameraDesc& c = scene_.camera;
    const CameraSettings& s = camera_;
    if (s.projection.set) c.projection = s.projection.value;
    if (s.eye.set) c.eye = s.eye.value;
    if (s.lookAt.set) c.lookAt = s.lookAt.value;
    if (s.up.set) c.up = s.up.value;
    if (s.nearPlane.set) c.nearPlane = s.nearPlane.value;
    if (s.farPlane.set) c.farPlane = s.farPlane.value;
    const char* fovKey = s.verticalFov.set ? "vertical_fov" : "horizontal_fov";
    const Setting<double>& fov = s.verticalFov.set ? s.verticalFov : s.horizontalFov;
    if (c.projection == Projection::Perspective) {
      if (s.orthoWidth.set) {
        fail(s.orthoWidth.where,
             "'ortho_width' applies only to orthographic cameras (the "
             "projection is perspective)");
      }
      if (s.horizontalFov.set) c.horizontalFov = s.horizontalFov.value * kPi / 180.0;
      if (s.verticalFov.set) {
        // (5.28): beta = 2 atan(a / e) with e = 1 / tan(alpha / 2) (5.27) and a = height / width,
        // so tan(beta / 2) = a tan(alpha / 2).
        const double a = double(scene_.film.height) / double(scene_.film.width);
        const double beta = s.verticalFov.value * kPi / 180.0;
        c.horizontalFov = 2.0 * std::atan(std::tan(0.5 * beta) / a);
        c.verticalFov = beta;
      }
    } else {
      if (fov.set) {
        fail(fov.where, std::string("'") + fovKey +
                            "' applies only to perspective cameras (the projection is "
                            "orthographic)");
      }
      if (s.orthoWidth.set) c.orthoHalfWidth = 0.5 * s.orthoWidth.value;
    }
    const SourceLocation cameraAt =
        s.section.line > 0 ? s.section : SourceLocation{scene_.sourceFile, 0, 0};
    const SourceLocation eyeAt =
        s.eye.set ? s.eye.where : (s.lookAt.set ? s.lookAt.where : cameraAt);
    if (c.eye == c.lookAt) {
      fail(eyeAt, "camera 'eye' and 'look_at' are the same point, so there is no view direction");
    }
    if (!std::isfinite(glm::length(c.eye - c.lookAt))) {
      fail(eyeAt, "camera 'eye' and 'look_at' are too far apart to subtract in double precision");
    }
    const Vec3 w = glm::normalize(c.eye - c.lookAt);
    if (!(glm::length(glm::cross(c.up, w)) > 1e-9 * glm::length(c.up))) {
      fail(s.up.set ? s.up.where : cameraAt,
           "camera 'up' is zero or parallel to the view direction from 'eye' to 'look_at'");
    }
    if (!(c.farPlane > c.nearPlane)) {
      fail(s.farPlane.set ? s.farPlane.where : s.nearPlane.where,
           "camera 'far' (" + scene_detail::formatNumber(c.farPlane) +
               ") must be greater than "
               "'near' (" +
               scene_detail::formatNumber(c.nearPlane) + ")");
    }
    // The camera itself is the final judge of what the pipelines can use.
    try {
      Camera(c, scene_.film.width, scene_.film.height);
    } catch (const InputError& e) {
      // Point at the key that decides: the field of view, the orthographic width or the eye.
      const std::string message = e.what();
      SourceLocation at = cameraAt;
      if (message.find("field of view") != std::string::npos && fov.set)
        at = fov.where;
      else if (message.find("corner") != std::string::npos && s.orthoWidth.set)
        at = s.orthoWidth.where;
      else if (message.find("eye") != std::string::npos ||
               message.find("look_at") != std::string::npos)
        at = eyeAt;
      fail(at, message);
    }
  }

  void resolveObjects() {
    std::vector<std::string> materialNames, definitionNames;
    for (const MaterialDesc& m : scene_.materials) materialNames.push_back(m.name);
    for (const auto& [name, d] : definitions_) definitionNames.push_back(name);
    for (PendingObject& o : pending_) {
      if (o.materialIndex) {
        scene_.objects.push_back(std::move(o.desc));
        continue;
      }
      if (!o.instance.name.empty()) {
        const auto it = definitions_.find(o.instance.name);
        if (it == definitions_.end()) {
          fail(o.instance.where, "unknown definition '" + o.instance.name + "'" +
                                     didYouMean(o.instance.name, definitionNames));
        }
        o.desc.shape = it->second.geometry.shape;
        o.desc.mesh = it->second.geometry.mesh;
        o.desc.definition = o.instance.name;
      }
      const std::string material = o.material.name.empty() ? "default" : o.material.name;
      auto it = materialIndex_.find(material);
      if (it == materialIndex_.end()) {
        if (!o.material.name.empty()) {
          fail(o.material.where,
               "unknown material '" + material + "'" + didYouMean(material, materialNames));
        }
        // Objects without a material use 'default': the file's, or else MaterialDesc's.
        MaterialDesc fallback;
        fallback.name = "default";
        it = materialIndex_.emplace("default", scene_.materials.size()).first;
        scene_.materials.push_back(fallback);
      }
      o.desc.material = static_cast<std::uint32_t>(it->second);
      // The tracer reads alpha on mesh hits only (SceneGeometry::meshHitFilter).
      const MaterialDesc& m = scene_.materials[it->second];
      if (o.desc.shape && m.alphaMode != AlphaMode::Opaque) {
        fail(o.material.name.empty() ? o.desc.where : o.material.where,
             "material '" + material + "' has alpha_mode " +
                 (m.alphaMode == AlphaMode::Mask ? "mask" : "blend") +
                 ", which applies only to mesh geometry (shape: mesh), not to an analytic shape");
      }
      scene_.objects.push_back(std::move(o.desc));
    }
  }

  void resolveCameraMedium() {
    std::vector<std::string> objectNames;
    for (const ObjectDesc& o : scene_.objects) objectNames.push_back(o.name);
    for (const Reference& r : cameraMedium_) {
      std::size_t found = scene_.objects.size(), count = 0;
      for (std::size_t i = 0; i < scene_.objects.size(); ++i) {
        if (scene_.objects[i].name != r.name) continue;
        found = i;
        ++count;
      }
      if (count == 0) {
        fail(r.where,
             "camera 'medium' names no object: '" + r.name + "'" + didYouMean(r.name, objectNames));
      }
      if (count > 1) {
        fail(r.where, "camera 'medium' names " + std::to_string(count) + " objects '" + r.name +
                          "'; give the one the eye is inside a name of its own");
      }
      const MaterialDesc& material = scene_.materials[scene_.objects[found].material];
      if (material.transmission == Color(0.0)) {
        fail(r.where, "camera 'medium' object '" + r.name + "' has material '" + material.name +
                          "', which transmits nothing (a medium needs a 'transmission')");
      }
      scene_.camera.medium.push_back(static_cast<std::uint32_t>(found));
    }
  }

  // Tori are built as their objects are read, which can be before the `render` section that
  // ends up deciding torus_roots (an including file's comes after its includes' objects): they
  // take the scene's final setting here. Objects that shared a torus (a definition's
  // instances) share its replacement.
  void applyTorusRoots() {
    const TorusRoots roots = scene_.settings.torusRoots;
    std::map<const Shape*, ShapePtr> rebuilt;
    for (ObjectDesc& o : scene_.objects) {
      const auto* torus = dynamic_cast<const Torus*>(o.shape.get());
      if (!torus || torus->roots() == roots) continue;
      ShapePtr& replacement = rebuilt[torus];
      if (!replacement) {
        replacement = std::make_shared<Torus>(torus->majorRadius(), torus->minorRadius(), roots);
      }
      o.shape = replacement;
    }
  }

  const std::vector<SceneOverride>& overrides_;
  std::vector<scene_detail::OverrideNode> overrideNodes_;
  scene_detail::LoadBudget budget_;
  std::deque<FileContext> files_;  // Values point at these: a deque keeps them in place
  std::vector<std::string> stack_, stackKeys_;  // the include chain, shown and canonical
  std::set<std::string> loaded_;
  std::uintmax_t totalBytes_ = 0;
  scene_detail::MeshCache meshes_;

  SceneDesc scene_;
  CameraSettings camera_;
  MediumNames cameraMedium_;
  Setting<int> width_, height_;
  Setting<Color> ambient_;
  std::map<std::string, std::size_t> materialIndex_;
  std::map<std::string, Definition> definitions_;
  std::vector<PendingObject> pending_;
};

}  // namespace

SceneOverride parseSceneOverride(const std::string& text) {
  SceneOverride o;
  o.text = text;
  const auto refuse = [&](const std::string& message) {
    throw InputError(overrideLocation(o) + ": " + message);
  };
  const std::size_t eq = text.find('=');
  if (eq == std::string::npos)
    refuse("an override is key.path=value, a value of the scene file (film.width=320)");
  const std::string path = text.substr(0, eq);
  o.value = text.substr(eq + 1);
  if (path.empty()) refuse("the path before '=' is empty");
  // objects[2].radius is objects.2.radius.
  std::string dotted;
  for (std::size_t i = 0; i < path.size(); ++i) {
    if (path[i] == ']') refuse("the path '" + path + "' has a ']' without '['");
    if (path[i] != '[') {
      dotted += path[i];
      continue;
    }
    const std::size_t close = path.find(']', i);
    if (close == std::string::npos) refuse("the path '" + path + "' has a '[' without ']'");
    const std::string index = path.substr(i + 1, close - i - 1);
    if (index.empty() || index.find_first_not_of("0123456789") != std::string::npos)
      refuse("'[" + index + "]' in the path '" + path + "' must be a list index (0, 1, ...)");
    if (close + 1 < path.size() && path[close + 1] != '.' && path[close + 1] != '[')
      refuse("the path '" + path + "' needs a '.' after ']'");
    dotted += "." + index;
    i = close;
  }
  std::size_t start = 0;
  while (true) {
    const std::size_t dot = dotted.find('.', start);
    const std::string step = dotted.substr(start, dot == std::string::npos ? dot : dot - start);
    if (step.empty()) refuse("the path '" + path + "' has an empty step");
    o.path.push_back(step);
    if (dot == std::string::npos) break;
    start = dot + 1;
  }
  return o;
}

std::string overrideLocation(const SceneOverride& override) {
  return "-D " + override.text + " (command line)";
}

SceneDesc loadScene(const std::string& path, const std::vector<SceneOverride>& overrides) {
  if (isGltfPath(path)) {
    if (!overrides.empty()) {
      throw InputError(overrideLocation(overrides.front()) + ": " + path +
                       " is a glTF file; overrides change the keys of YAML scene files (place "
                       "the model in one, objects: [{gltf: " +
                       fs::path(path).filename().string() + "}])");
    }
    return loadGltfScene(path);
  }
  // No location exists yet: the message is "path: scene file not found" and the like.
  const std::string text = readFileLimited(path, kMaxSceneFileBytes, "scene file");
  return Loader(overrides).load(path, text);
}

SceneDesc loadSceneFromString(const std::string& text, const std::string& virtualName,
                              const std::vector<SceneOverride>& overrides) {
  if (text.size() > kMaxSceneFileBytes) {
    throw InputError(virtualName + ": scene text is " + std::to_string(text.size()) +
                     " bytes, more than the limit of " + std::to_string(kMaxSceneFileBytes));
  }
  return Loader(overrides).load(virtualName, text);
}

}  // namespace crossray
