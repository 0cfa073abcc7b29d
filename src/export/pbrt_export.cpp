// The pbrt-v4 exporter (docs/export.md, "pbrt-v4"): one .pbrt file in pbrt-v4's scene format,
// checked against the format's documentation (no pbrt-v4 binary is packaged for Debian 12).
//
// Handedness: pbrt's LookAt builds a left-handed camera space (x = up x view direction, which is
// crossray's left), and pbrt's raster x grows with camera-space x. `Scale -1 1 1` before LookAt
// mirrors camera-space x, so a point right of crossray's view axis lands right in pbrt's image.
//
// Radiance: pbrt's "diffuse" BRDF is R/pi. crossray's book Lambert term is D (N.L) with no 1/pi
// (7.6), so under `lambert: book` every light is scaled by pi, which makes R/pi (N.L) pi C0 the
// book's D (N.L) C0 exactly; under `lambert: normalized` (D/pi) the lights are written as given.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <initializer_list>
#include <string>
#include <vector>

#include "export/export_common.hpp"
#include "export/export_formats.hpp"
#include "geometry/shapes/cone.hpp"
#include "geometry/shapes/cylinder.hpp"
#include "geometry/shapes/disk.hpp"
#include "geometry/shapes/plane.hpp"
#include "geometry/shapes/sphere.hpp"
#include "geometry/shapes/torus.hpp"
#include "math/errors.hpp"

namespace crossray {

namespace {

constexpr double kDegrees = 180.0 / kPi;

// Nine significant digits: the text round-trips the 32-bit floats pbrt reads, and is the same
// for the same scene on every machine (exactNumber's shortest double text would carry digits a
// float drops). -0 is written as 0.
std::string num(double v) {
  if (finiteNumber(v) == 0.0) v = 0.0;
  char buffer[32];
  std::snprintf(buffer, sizeof(buffer), "%.9g", v);
  return buffer;
}

std::string quoted(const std::string& text) {
  std::string out = "\"";
  for (char c : text) {
    switch (c) {
      case '"': out += "\\\""; break;
      case '\\': out += "\\\\"; break;
      case '\n': out += "\\n"; break;
      case '\r': out += "\\r"; break;
      case '\t': out += "\\t"; break;
      default: out += c;
    }
  }
  return out + "\"";
}

std::string numbers(std::initializer_list<double> values) {
  std::string out = "[";
  for (double v : values) {
    out += ' ';
    out += num(v);
  }
  return out + " ]";
}

std::string vec(const Vec3& v) { return numbers({v.x, v.y, v.z}); }

// The 16 numbers of `Transform [...]`: pbrt reads them column by column (its parser transposes
// the row-major array it fills), which is GLM's storage order, m[column][row].
std::string transformDirective(const Mat4& m) {
  std::string out = "Transform [";
  for (int column = 0; column < 4; ++column) {
    for (int row = 0; row < 4; ++row) {
      out += ' ';
      out += num(m[column][row]);
    }
  }
  return out + " ]";
}

class PbrtWriter {
 public:
  PbrtWriter(const SceneDesc& scene, const ExportOptions& options,
             ExportApproximations& approximations)
      : scene_(scene), options_(options), approximations_(approximations) {}

  std::string write(const std::string& mainName) {
    // The image pbrt writes: the main file's name with .exr for .pbrt.
    const std::size_t dot = mainName.rfind('.');
    imageName_ = (dot == std::string::npos ? mainName : mainName.substr(0, dot)) + ".exr";
    writeHeader(mainName);
    writeCamera();
    out_ += "\nWorldBegin\n";
    writeLights();
    writeMaterials();
    for (std::size_t i = 0; i < scene_.objects.size(); ++i) writeObject(scene_.objects[i], i);
    return out_;
  }

 private:
  // pi under the book's Lambert term (see the top of this file), 1 under the normalized one.
  double lightScale() const { return lambertLightScale(scene_); }

  void writeHeader(const std::string& mainName) {
    out_ += "# pbrt-v4 scene exported by crossray export";
    if (!scene_.sourceFile.empty()) out_ += " from " + oneLine(scene_.sourceFile);
    out_ += " (docs/export.md).\n# Render it with: pbrt " + oneLine(mainName) + "\n\n";
  }

  void writeCamera() {
    const CameraDesc& c = scene_.camera;
    const FilmDesc& film = scene_.film;
    out_ += "# pbrt's camera space is left-handed: mirror x so the image is not flipped.\n";
    out_ += "Scale -1 1 1\n";
    out_ += "LookAt " + num(c.eye.x) + " " + num(c.eye.y) + " " + num(c.eye.z) + "  " +
            num(c.lookAt.x) + " " + num(c.lookAt.y) + " " + num(c.lookAt.z) + "  " + num(c.up.x) +
            " " + num(c.up.y) + " " + num(c.up.z) + "\n";
    const double aspect = double(film.height) / double(film.width);
    if (c.projection == Projection::Perspective) {
      // pbrt's fov spans the shorter image axis: the vertical one of a landscape film (5.28).
      const double fov = film.width > film.height
                             ? 2.0 * std::atan(std::tan(c.horizontalFov / 2.0) * aspect)
                             : c.horizontalFov;
      out_ += "Camera \"perspective\" \"float fov\" " + numbers({fov * kDegrees}) + "\n";
    } else {
      // The orthographic screen window is in camera-space units: the view rectangle itself.
      const double w = c.orthoHalfWidth, h = c.orthoHalfWidth * aspect;
      out_ += "Camera \"orthographic\" \"float screenwindow\" " + numbers({-w, w, -h, h}) + "\n";
    }
    out_ += "Film \"rgb\" \"integer xresolution\" [ " + std::to_string(film.width) +
            " ] \"integer yresolution\" [ " + std::to_string(film.height) +
            " ] \"string filename\" [ " + quoted(imageName_) + " ]\n";
    // crossray's box filter: equal weights over the pixel square.
    out_ += "PixelFilter \"box\" \"float xradius\" [ 0.5 ] \"float yradius\" [ 0.5 ]\n";
    // crossray's strata (sampling.hpp): rows the largest divisor of spp not above its square
    // root; one sample is the pixel centre, more are jittered inside their strata.
    int rows = 1;
    for (int r = 1; r * r <= film.samplesPerPixel; ++r) {
      if (film.samplesPerPixel % r == 0) rows = r;
    }
    const int columns = film.samplesPerPixel / rows;
    out_ += "Sampler \"stratified\" \"integer xsamples\" [ " + std::to_string(columns) +
            " ] \"integer ysamples\" [ " + std::to_string(rows) + " ] \"bool jitter\" [ " +
            (film.samplesPerPixel == 1 ? "false" : "true") + " ]\n";
    // pbrt counts the camera ray's hit as the first of maxdepth bounces: crossray's max_depth 0
    // (direct lighting only) is pbrt's 1.
    out_ += "Integrator \"path\" \"integer maxdepth\" [ " +
            std::to_string(scene_.settings.maxDepth + 1) + " ]\n";
    if (scene_.settings.maxDepth > 0 && anyNonSpecularMaterial()) {
      approximations_.note("render.max_depth " + std::to_string(scene_.settings.maxDepth) +
                           ": pbrt's path tracer adds the diffuse and glossy interreflections "
                           "that Whitted transport leaves out");
    }
    if (!scene_.settings.shadows) {
      approximations_.note("render.shadows false: pbrt always traces shadows");
    }
    if (scene_.settings.transmissiveShadows == TransmissiveShadows::Filtered) {
      approximations_.note(
          "render.transmissive_shadows filtered: pbrt's direct light stops at glass (its "
          "light through glass comes from paths, as caustics)");
    }
  }

  bool anyNonSpecularMaterial() const {
    for (const ObjectDesc& object : scene_.objects) {
      const MaterialDesc& m = scene_.materials[object.material];
      if (maxComponent(m.transmission) > 0.0 || maxComponent(m.mirror) > 0.0) continue;
      if (maxComponent(m.diffuse) > 0.0 || maxComponent(m.specular) > 0.0) return true;
    }
    return false;
  }

  void writeLights() {
    if (scene_.environment) {
      approximations_.note("environment " + scene_.environment->where +
                           ": not written (pbrt's image lights take equal-area square images); "
                           "the background is black");
    } else if (maxComponent(scene_.settings.background) > 0.0) {
      // Seen directly it is exact; pbrt's infinite light also lights the scene.
      out_ += "# render.background\nLightSource \"infinite\" \"rgb L\" " +
              vec(scene_.settings.background) + "\n";
      approximations_.note("render.background " + noteTriple(scene_.settings.background) +
                           ": written as pbrt's infinite light, which also lights the scene "
                           "(crossray's background only shows behind it and in mirrors)");
    }
    if (maxComponent(scene_.ambient) > 0.0) {
      approximations_.note("ambient " + noteTriple(scene_.ambient) +
                           ": dropped (pbrt has no ambient term)");
    }
    for (std::size_t i = 0; i < scene_.lights.size(); ++i) writeLight(scene_.lights[i], i);
  }

  // (7.3) as pbrt's inverse-square falloff, a factor on the light's scale.
  double attenuationScale(const LightDesc& light, const std::string& label) {
    return inverseSquareScale(scene_, light, label, "pbrt's point and spot lights",
                              approximations_);
  }

  void writeLight(const LightDesc& light, std::size_t index) {
    const std::string label = lightLabel(scene_, index);
    out_ += "# " + label + "\n";
    switch (light.type) {
      case LightType::Directional:
        // Light travels from `from` to `to`.
        out_ += "LightSource \"distant\" \"rgb L\" " + vec(light.color) +
                " \"point3 from\" [ 0 0 0 ] \"point3 to\" " + vec(light.direction) +
                scaleParameter(lightScale()) + "\n";
        break;
      case LightType::Point:
        out_ += "LightSource \"point\" \"rgb I\" " + vec(light.color) + " \"point3 from\" " +
                vec(light.position) +
                scaleParameter(lightScale() * attenuationScale(light, label)) + "\n";
        break;
      case LightType::Spot: {
        // pbrt's spot: full inside coneangle - conedeltaangle, nothing beyond coneangle, a
        // smoothstep of the cosine between (its parameter is "conedeltaangle", not "conedelta").
        double outer = 0.0, delta = 0.0;
        if (light.spotFalloff == SpotFalloff::Cone) {
          outer = light.outerConeAngle;
          delta = light.outerConeAngle - light.innerConeAngle;
          approximations_.note(label +
                               ": the cone's t^2 falloff between its angles is written as "
                               "pbrt's smoothstep (the same angles)");
        } else if (light.spotExponent == 0.0) {
          outer = kPi / 2.0;  // cos^0: uniform over the half space, as pbrt's 90-degree cone
        } else {
          // cos^p falls to 1% at acos(0.01^(1/p)); the smoothstep runs from there to the axis.
          outer = std::min(kPi / 2.0, spotExponentAngle(light.spotExponent, 0.01));
          delta = outer;
          approximations_.note(label + ": spot_exponent " + noteNumber(light.spotExponent) +
                               " (cos^p, the book's spot) written as pbrt's cone of " +
                               noteNumber(outer * kDegrees) +
                               " degrees (where cos^p falls to 1%) with a smoothstep falloff");
        }
        out_ += "LightSource \"spot\" \"rgb I\" " + vec(light.color) + " \"point3 from\" " +
                vec(light.position) + " \"point3 to\" " + vec(light.position + light.direction) +
                " \"float coneangle\" " + numbers({outer * kDegrees}) +
                " \"float conedeltaangle\" " + numbers({delta * kDegrees}) +
                scaleParameter(lightScale() * attenuationScale(light, label)) + "\n";
        break;
      }
    }
  }

  static std::string scaleParameter(double scale) {
    return scale == 1.0 ? std::string() : " \"float scale\" " + numbers({scale});
  }

  void writeMaterials() {
    const std::vector<bool> used = usedMaterials(scene_);
    for (std::size_t i = 0; i < scene_.materials.size(); ++i) {
      if (used[i]) writeMaterial(scene_.materials[i]);
    }
  }

  void writeMaterial(const MaterialDesc& m) {
    const std::string label = materialLabel(m);
    if (m.hasMaps()) {
      approximations_.note(label +
                           ": texture maps dropped (the pbrt export writes constant "
                           "materials)");
    }
    if (m.alphaMode == AlphaMode::Blend) {
      // pbrt-v4's "alpha" parameter is a stochastic cut-out test per ray, not a composite.
      approximations_.note(label +
                           ": alphaMode blend dropped (written opaque; pbrt's alpha is a "
                           "cut-out test, not over-compositing)");
    } else if (m.alphaMode == AlphaMode::Mask || m.alpha < 1.0) {
      approximations_.note(label + ": alpha dropped (written opaque)");
    }
    if (!m.doubleSided) {
      approximations_.note(label + ": single-sided, but pbrt draws back faces too");
    }
    const double surface = std::max(maxComponent(m.diffuse), maxComponent(m.specular));
    const double mirror = maxComponent(m.mirror);
    if (maxComponent(m.transmission) > 0.0) {
      out_ += "MakeNamedMaterial " + quoted(m.name) + "\n  \"string type\" [ \"dielectric\" ] " +
              "\"float eta\" " + numbers({m.ior}) + "\n";
      approximations_.note(label + ": transmission " + noteTriple(m.transmission) + " and mirror " +
                           noteTriple(m.mirror) + " written as pbrt's dielectric (eta " +
                           noteNumber(m.ior) +
                           "), whose Fresnel terms alone weigh reflection and refraction" +
                           (surface > 0.0 ? "; its diffuse and highlight terms are dropped" : ""));
      return;
    }
    if (mirror == 0.0) {
      out_ += "MakeNamedMaterial " + quoted(m.name) + "\n" + surfaceBody(m, 1.0, label);
      return;
    }
    const std::string conductor = "  \"string type\" [ \"conductor\" ] \"rgb reflectance\" ";
    const std::string fresnel =
        "smooth conductor (its Fresnel term brightens it towards grazing angles)";
    if (surface == 0.0) {
      out_ += "MakeNamedMaterial " + quoted(m.name) + "\n" + conductor + vec(m.mirror) +
              " \"float roughness\" [ 0 ]\n";
      approximations_.note(label + ": mirror " + noteTriple(m.mirror) + " written as pbrt's " +
                           fresnel + " of that normal-incidence reflectance");
      return;
    }
    // crossray adds the surface terms and the mirror ray; pbrt's mix picks one of two materials
    // per hit with probability 1 - amount and amount, so on average it is their weighted sum.
    // Dividing each reflectance by its weight gives the sum, within 1 when the two maxima add
    // up to at most 1.
    const double amount = mirror / (surface + mirror);
    const std::string surfaceName = m.name + " surface", mirrorName = m.name + " mirror";
    out_ += "MakeNamedMaterial " + quoted(surfaceName) + "\n" +
            surfaceBody(m, 1.0 / (1.0 - amount), label);
    out_ += "MakeNamedMaterial " + quoted(mirrorName) + "\n" + conductor +
            vec(glm::min(m.mirror / amount, Color(1.0))) + " \"float roughness\" [ 0 ]\n";
    out_ += "MakeNamedMaterial " + quoted(m.name) +
            "\n  \"string type\" [ \"mix\" ] \"string materials\" [ " + quoted(surfaceName) + " " +
            quoted(mirrorName) + " ] \"float amount\" " + numbers({amount}) + "\n";
    approximations_.note(label + ": its surface and mirror " + noteTriple(m.mirror) +
                         " written as pbrt's mix of the surface (weight " +
                         noteNumber(1.0 - amount) + ") and a " + fresnel + " (weight " +
                         noteNumber(amount) + "), each reflectance divided by its weight" +
                         (surface + mirror > 1.0 ? ", clamped to 1" : ""));
  }

  // The "string type" line of a material without mirror or transmission; `scale` multiplies
  // its reflectance (clamped to 1), for the surface part of a mix.
  std::string surfaceBody(const MaterialDesc& m, double scale, const std::string& label) {
    auto reflectance = [&](const Color& c) {
      return " \"rgb reflectance\" " + vec(glm::min(c * scale, Color(1.0)));
    };
    switch (m.model) {
      case BrdfModel::BlinnPhong:
      case BrdfModel::Phong: {
        if (maxComponent(m.specular) == 0.0) {
          return "  \"string type\" [ \"diffuse\" ]" + reflectance(m.diffuse) + "\n";
        }
        // A Blinn-Phong exponent m and a Beckmann slope alpha give the same highlight width
        // for m = 2 / alpha^2 - 2 (Walter et al. 2007); pbrt's Trowbridge-Reitz alpha is
        // taken equal to that slope.
        const double alpha = std::sqrt(2.0 / (m.shininess + 2.0));
        approximations_.note(
            label + ": the " + (m.model == BrdfModel::Phong ? "Phong" : "Blinn-Phong") +
            " highlight (specular " + noteTriple(m.specular) + ", shininess " +
            noteNumber(m.shininess) + ") written as pbrt's coateddiffuse, roughness " +
            noteNumber(alpha) + " = sqrt(2 / (m + 2))");
        return "  \"string type\" [ \"coateddiffuse\" ]" + reflectance(m.diffuse) +
               " \"float roughness\" " + numbers({alpha}) + " \"bool remaproughness\" [ false ]\n";
      }
      case BrdfModel::CookTorrance: {
        // The Beckmann RMS slope m (7.71) taken as pbrt's Trowbridge-Reitz alpha.
        const bool metal = m.diffuseFraction == 0.0;
        approximations_.note(label + ": Cook-Torrance (Beckmann roughness " +
                             noteNumber(m.roughnessX) + ", " + noteNumber(m.roughnessY) +
                             ") written as pbrt's " + (metal ? "conductor" : "coateddiffuse") +
                             " with that Trowbridge-Reitz alpha");
        return std::string("  \"string type\" [ \"") + (metal ? "conductor" : "coateddiffuse") +
               "\" ]" + reflectance(metal ? m.specular : m.diffuse * m.diffuseFraction) +
               " \"float uroughness\" " + numbers({m.roughnessX}) + " \"float vroughness\" " +
               numbers({m.roughnessY}) + " \"bool remaproughness\" [ false ]\n";
      }
      case BrdfModel::MetallicRoughness: {
        const double alpha = m.roughness * m.roughness;  // glTF's alpha = roughness^2
        const bool metal = m.metallic >= 0.5;
        noteMetallicRoughness(scene_, m,
                              std::string("pbrt's ") + (metal ? "conductor" : "coateddiffuse") +
                                  " with alpha roughness^2 (metallic " + noteNumber(m.metallic) +
                                  ")",
                              approximations_);
        return std::string("  \"string type\" [ \"") + (metal ? "conductor" : "coateddiffuse") +
               "\" ]" + reflectance(m.diffuse) + " \"float roughness\" " + numbers({alpha}) +
               " \"bool remaproughness\" [ false ]\n";
      }
    }
    return {};
  }

  void writeObject(const ObjectDesc& object, std::size_t index) {
    const std::string label = objectLabel(scene_, index);
    const MaterialDesc& material = scene_.materials[object.material];
    out_ += "\n# " + label + "\nAttributeBegin\n";
    out_ += "  " + transformDirective(object.objectToWorld.matrix()) + "\n";
    out_ += "  NamedMaterial " + quoted(material.name) + "\n";
    if (maxComponent(material.emission) > 0.0) {
      out_ += "  AreaLightSource \"diffuse\" \"rgb L\" " + vec(material.emission) +
              " \"bool twosided\" [ true ]\n";
      approximations_.note(label + ": emission " + noteTriple(material.emission) +
                           " written as pbrt's area light, which also lights other objects");
    }
    if (object.mesh) {
      writeTriangleMesh(*object.mesh);
    } else {
      writeShape(object, label);
    }
    out_ += "AttributeEnd\n";
  }

  void writeShape(const ObjectDesc& object, const std::string& label) {
    const Shape& shape = *object.shape;
    if (const auto* sphere = dynamic_cast<const Sphere*>(&shape)) {
      out_ += "  Shape \"sphere\" \"float radius\" " + numbers({sphere->radius()}) + "\n";
    } else if (const auto* disk = dynamic_cast<const Disk*>(&shape)) {
      out_ += "  Shape \"disk\" \"float radius\" " + numbers({disk->radius()}) + "\n";
    } else if (const auto* cylinder = dynamic_cast<const Cylinder*>(&shape)) {
      const std::string radius = " \"float radius\" " + numbers({cylinder->radius()});
      out_ += "  Shape \"cylinder\"" + radius + " \"float zmin\" [ 0 ] \"float zmax\" " +
              numbers({cylinder->height()}) + "\n";
      if (cylinder->capped()) {
        // The base cap's normal is -z, as crossray's (pbrt's disk faces +z).
        out_ += "  AttributeBegin\n    ReverseOrientation\n    Shape \"disk\"" + radius +
                "\n  AttributeEnd\n";
        out_ +=
            "  Shape \"disk\" \"float height\" " + numbers({cylinder->height()}) + radius + "\n";
      }
    } else if (dynamic_cast<const Plane*>(&shape)) {
      writePlaneSquare(object, label);
    } else if (dynamic_cast<const Cone*>(&shape) || dynamic_cast<const Torus*>(&shape)) {
      // pbrt-v4 has no cone or torus (its analytic shapes are the sphere, disk and cylinder).
      const int level = exportTessellationLevel(scene_, object, options_);
      approximations_.note(label + ": " + std::string(shape.typeName()) + " tessellated at level " +
                           std::to_string(level) + " (pbrt-v4 has no " +
                           std::string(shape.typeName()) + ")");
      writeTriangleMesh(tessellations_.tessellate(scene_, object, level, label));
    } else {
      // Box, rectangle, triangle: flat faces, so their tessellation is the shape itself.
      writeTriangleMesh(tessellations_.tessellate(scene_, object, 1, label));
    }
  }

  // The infinite plane as the square of it that holds every point within camera.far of the
  // eye: all that crossray's primary rays reach (they end at far).
  void writePlaneSquare(const ObjectDesc& object, const std::string& label) {
    const Vec3 centre = object.objectToWorld.inversePoint(scene_.camera.eye);
    // A world distance d is at most d * |M^-1| in object space; the Frobenius norm bounds it.
    const Mat3 inverse(object.objectToWorld.inverse());
    double frobenius = 0.0;
    for (int c = 0; c < 3; ++c) frobenius += glm::dot(inverse[c], inverse[c]);
    const double half = scene_.camera.farPlane * std::sqrt(frobenius);
    approximations_.note(
        label + ": the infinite plane written as a square of half-size " + noteNumber(half) +
        " around the camera (all that primary rays reach, "
        "camera.far " +
        noteNumber(scene_.camera.farPlane) + "); reflected and shadow rays end there");
    TriangleMesh square;
    const double x0 = centre.x - half, x1 = centre.x + half;
    const double y0 = centre.y - half, y1 = centre.y + half;
    square.positions = {{x0, y0, 0.0}, {x1, y0, 0.0}, {x1, y1, 0.0}, {x0, y1, 0.0}};
    square.normals.assign(4, Vec3(0.0, 0.0, 1.0));
    square.uvs = {{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}};  // the plane's uv = (x, y)
    square.triangles = {{0, 1, 2}, {0, 2, 3}};
    writeTriangleMesh(square);
  }

  // Inline, one vertex per line. pbrt's triangles face (p0 - p2) x (p1 - p2), which is
  // crossray's counter-clockwise front (7.23); given normals also orient them.
  void writeTriangleMesh(const TriangleMesh& mesh) {
    out_ += "  Shape \"trianglemesh\"\n    \"point3 P\" [\n";
    for (const Vec3& p : mesh.positions)
      out_ += "      " + num(p.x) + " " + num(p.y) + " " + num(p.z) + "\n";
    out_ += "    ]\n";
    if (!mesh.normals.empty() && mesh.normals.size() == mesh.positions.size()) {
      out_ += "    \"normal N\" [\n";
      for (const Vec3& n : mesh.normals)
        out_ += "      " + num(n.x) + " " + num(n.y) + " " + num(n.z) + "\n";
      out_ += "    ]\n";
    }
    if (!mesh.uvs.empty() && mesh.uvs.size() == mesh.positions.size()) {
      out_ += "    \"point2 uv\" [\n";
      for (const Vec2& uv : mesh.uvs) out_ += "      " + num(uv.x) + " " + num(uv.y) + "\n";
      out_ += "    ]\n";
    }
    out_ += "    \"integer indices\" [\n";
    for (const auto& t : mesh.triangles) {
      out_ += "      " + std::to_string(t[0]) + " " + std::to_string(t[1]) + " " +
              std::to_string(t[2]) + "\n";
    }
    out_ += "    ]\n";
  }

  const SceneDesc& scene_;
  const ExportOptions& options_;
  ExportApproximations& approximations_;
  ExportTessellations tessellations_;
  std::string imageName_;
  std::string out_;
};

}  // namespace

std::vector<ExportedFile> exportPbrt(const SceneDesc& scene, const std::string& mainName,
                                     const ExportOptions& options,
                                     ExportApproximations& approximations) {
  PbrtWriter writer(scene, options, approximations);
  return {ExportedFile{mainName, writer.write(mainName)}};
}

}  // namespace crossray
