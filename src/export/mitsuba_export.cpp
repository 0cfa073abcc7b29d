// Mitsuba 3 XML (docs/export.md, "Mitsuba 3"). Spheres (under a similarity transform), disks
// and rectangles are Mitsuba's own shapes; every other shape is tessellated and, like meshes,
// written as a binary PLY file beside the XML. Lights and materials map to Mitsuba's closest
// emitters and BSDFs; what is not exact is noted once per element.
#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "export/export_common.hpp"
#include "export/export_formats.hpp"
#include "geometry/shapes/disk.hpp"
#include "geometry/shapes/rectangle.hpp"
#include "geometry/shapes/sphere.hpp"
#include "math/errors.hpp"

namespace crossray {

namespace {

// Text in an XML attribute value: its markup characters as entities.
std::string attributeText(const std::string& text) {
  std::string out;
  for (const char c : text) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      case '\'': out += "&apos;"; break;
      default: out += c;
    }
  }
  return out;
}

std::string triple(const Vec3& v) {
  return exactNumber(v.x) + ", " + exactNumber(v.y) + ", " + exactNumber(v.z);
}

// Mitsuba's <matrix value="..."/> is row-major; GLM stores columns.
std::string matrixText(const Mat4& m) {
  std::string text;
  for (int row = 0; row < 4; ++row) {
    for (int column = 0; column < 4; ++column) {
      if (!text.empty()) text += ' ';
      text += exactNumber(m[column][row]);
    }
  }
  return text;
}

// A name in an XML comment: printable ASCII, and no "--" (which would end it).
std::string commentText(const std::string& name) {
  std::string text;
  for (const char c : name) {
    const char shown = c >= ' ' && c <= '~' ? c : '_';
    if (shown == '-' && !text.empty() && text.back() == '-') {
      text += '_';
    } else {
      text += shown;
    }
  }
  return text;
}

void appendLittleEndian(std::string& out, std::uint32_t bits) {
  for (int i = 0; i < 4; ++i) out += char((bits >> (8 * i)) & 0xffu);
}
void appendFloat(std::string& out, double value) {
  appendLittleEndian(out, std::bit_cast<std::uint32_t>(float(value)));
}

// Binary little-endian PLY: float positions, normals and uvs when the mesh has them, triangles
// as uchar-counted int lists (what Mitsuba's ply plugin reads).
std::string plyBytes(const TriangleMesh& mesh) {
  const bool normals = !mesh.normals.empty();
  const bool uvs = !mesh.uvs.empty();
  std::string out = "ply\nformat binary_little_endian 1.0\ncomment crossray export\n";
  out += "element vertex " + std::to_string(mesh.positions.size()) + "\n";
  out += "property float x\nproperty float y\nproperty float z\n";
  if (normals) out += "property float nx\nproperty float ny\nproperty float nz\n";
  if (uvs) out += "property float u\nproperty float v\n";
  out += "element face " + std::to_string(mesh.triangles.size()) + "\n";
  out += "property list uchar int vertex_indices\nend_header\n";
  for (std::size_t i = 0; i < mesh.positions.size(); ++i) {
    for (int k = 0; k < 3; ++k) appendFloat(out, mesh.positions[i][k]);
    if (normals) {
      for (int k = 0; k < 3; ++k) appendFloat(out, mesh.normals[i][k]);
    }
    if (uvs) {
      for (int k = 0; k < 2; ++k) appendFloat(out, mesh.uvs[i][k]);
    }
  }
  for (const auto& triangle : mesh.triangles) {
    out += char(3);
    for (const std::uint32_t index : triangle) appendLittleEndian(out, index);
  }
  return out;
}

// If `m`'s linear part is a rotation (or reflection) times a uniform scale s, s; else 0. A
// Mitsuba sphere can only be placed by such a transform (it keeps a centre and a radius).
double uniformScale(const Mat4& m) {
  const Vec3 c0(m[0]), c1(m[1]), c2(m[2]);
  const double s2 = glm::dot(c0, c0);
  const double tolerance = 1e-12 * s2;
  const bool uniform =
      std::abs(glm::dot(c1, c1) - s2) <= tolerance &&
      std::abs(glm::dot(c2, c2) - s2) <= tolerance && std::abs(glm::dot(c0, c1)) <= tolerance &&
      std::abs(glm::dot(c0, c2)) <= tolerance && std::abs(glm::dot(c1, c2)) <= tolerance;
  return uniform ? std::sqrt(s2) : 0.0;
}

bool isBlack(const Color& c) { return maxComponent(c) <= 0.0; }

class MitsubaWriter {
 public:
  MitsubaWriter(const SceneDesc& scene, const std::string& mainName, const ExportOptions& options,
                ExportApproximations& approximations)
      : scene_(scene), mainName_(mainName), options_(options), notes_(approximations) {
    const std::size_t dot = mainName.rfind('.');
    meshFolder_ = (dot == std::string::npos ? mainName : mainName.substr(0, dot)) + "_meshes/";
    // Mitsuba's diffuse BSDF is R/pi: under lambert: book every light carries the pi.
    lightScale_ = lambertLightScale(scene);
  }

  std::vector<ExportedFile> write() {
    files_.push_back({mainName_, ""});  // the main file, filled last
    line("<?xml version=\"1.0\" encoding=\"utf-8\"?>");
    line("<!-- crossray export of " + commentText(scene_.sourceFile) +
         " (docs/export.md, \"Mitsuba 3\"). Render with: mitsuba -Dspp=N FILE.xml -->");
    line("<scene version=\"3.0.0\">");
    ++depth_;
    integrator();
    sensor();
    environment();
    for (std::size_t i = 0; i < scene_.lights.size(); ++i) emitter(i);
    const std::vector<bool> used = usedMaterials(scene_);
    for (std::size_t i = 0; i < scene_.materials.size(); ++i) {
      if (used[i]) material(i);
    }
    for (std::size_t i = 0; i < scene_.objects.size(); ++i) shape(i);
    --depth_;
    line("</scene>");
    files_[0].bytes = xml_;
    return std::move(files_);
  }

 private:
  void line(const std::string& text) {
    xml_.append(std::size_t(2 * depth_), ' ');
    xml_ += text;
    xml_ += '\n';
  }
  void open(const std::string& tag) {
    line(tag);
    ++depth_;
  }
  void close(const std::string& tag) {
    --depth_;
    line(tag);
  }
  void toWorld(const Mat4& m) {
    open("<transform name=\"to_world\">");
    line("<matrix value=\"" + matrixText(m) + "\"/>");
    close("</transform>");
  }
  // <bsdf type="TYPE">, with the material's id on the outermost one.
  void openBsdf(const std::string& type) {
    open("<bsdf type=\"" + type + "\"" + (bsdfId_.empty() ? "" : " id=\"" + bsdfId_ + "\"") + ">");
    bsdfId_.clear();
  }
  void rgb(const std::string& name, const Color& c) {
    line("<rgb name=\"" + name + "\" value=\"" + triple(c) + "\"/>");
  }

  void integrator() {
    const SceneDesc& s = scene_;
    const bool recursive = std::any_of(s.materials.begin(), s.materials.end(), [](const auto& m) {
      return !isBlack(m.mirror) || !isBlack(m.transmission);
    });
    // Mitsuba's max_depth counts path segments: 2 is direct lighting, each mirror or glass
    // bounce of Whitted's recursion adds one.
    int maxDepth = 2;
    if (recursive && s.settings.maxDepth > 0) {
      maxDepth = s.settings.maxDepth + 2;
      notes_.note("render.max_depth " + std::to_string(s.settings.maxDepth) +
                  ": Whitted transport written as Mitsuba's path tracer with max_depth " +
                  std::to_string(maxDepth) + ", which adds diffuse interreflection");
    }
    if (!s.settings.shadows) {
      notes_.note(
          "render.shadows false written as shadowed lighting (Mitsuba always traces "
          "shadows)");
    }
    if (s.settings.transmissiveShadows == TransmissiveShadows::Filtered) {
      notes_.note(
          "render.transmissive_shadows filtered written as opaque shadows (a point "
          "light's shadow ray cannot pass Mitsuba's dielectric)");
    }
    // Overridable on Mitsuba's command line (mitsuba -Dspp=256 -Dwidth=320 -Dheight=180).
    line("<default name=\"spp\" value=\"" + std::to_string(s.film.samplesPerPixel) + "\"/>");
    line("<default name=\"width\" value=\"" + std::to_string(s.film.width) + "\"/>");
    line("<default name=\"height\" value=\"" + std::to_string(s.film.height) + "\"/>");
    line("<default name=\"max_depth\" value=\"" + std::to_string(maxDepth) + "\"/>");
    open("<integrator type=\"path\">");
    line("<integer name=\"max_depth\" value=\"$max_depth\"/>");
    close("</integrator>");
  }

  void sensor() {
    const CameraDesc& c = scene_.camera;
    const bool perspective = c.projection == Projection::Perspective;
    open(std::string("<sensor type=\"") + (perspective ? "perspective" : "orthographic") + "\">");
    if (perspective) {
      // The field of view the file gave is the one a new film size keeps, in both (resizeFilm).
      const bool vertical = c.verticalFov.has_value();
      const double fov = vertical ? *c.verticalFov : c.horizontalFov;
      line("<float name=\"fov\" value=\"" + exactNumber(fov * 180.0 / kPi) + "\"/>");
      line(std::string("<string name=\"fov_axis\" value=\"") + (vertical ? "y" : "x") + "\"/>");
    }
    line("<float name=\"near_clip\" value=\"" + exactNumber(c.nearPlane) + "\"/>");
    line("<float name=\"far_clip\" value=\"" + exactNumber(c.farPlane) + "\"/>");
    // Mitsuba's camera looks down +z with +x to the image's left; lookat builds that frame
    // from the same eye, target and up as crossray's, so the images agree without a flip.
    open("<transform name=\"to_world\">");
    if (!perspective) {
      // Mitsuba's orthographic view is x in [-1, 1], y in [-h/w, h/w]: crossray's is that
      // times the half width (CameraDesc::orthoHalfWidth).
      line("<scale value=\"" + exactNumber(c.orthoHalfWidth) + ", " +
           exactNumber(c.orthoHalfWidth) + ", 1\"/>");
    }
    line("<lookat origin=\"" + triple(c.eye) + "\" target=\"" + triple(c.lookAt) + "\" up=\"" +
         triple(c.up) + "\"/>");
    close("</transform>");
    if (!c.medium.empty()) {
      notes_.note("camera 'medium' left out (the eye is in air in Mitsuba)");
    }
    // A perfect square of samples is crossray's stratified grid; other counts are random.
    const int spp = scene_.film.samplesPerPixel;
    const int root = int(std::lround(std::sqrt(double(spp))));
    const bool square = root * root == spp;
    open(std::string("<sampler type=\"") + (square ? "stratified" : "independent") + "\">");
    line("<integer name=\"sample_count\" value=\"$spp\"/>");
    close("</sampler>");
    open("<film type=\"hdrfilm\">");
    line("<integer name=\"width\" value=\"$width\"/>");
    line("<integer name=\"height\" value=\"$height\"/>");
    line("<string name=\"component_format\" value=\"float32\"/>");
    line("<rfilter type=\"box\"/>");
    close("</film>");
    close("</sensor>");
  }

  void environment() {
    if (scene_.environment) {
      notes_.note("environment left out (a Mitsuba envmap would also light the scene)");
    }
    if (!isBlack(scene_.ambient)) {
      notes_.note("ambient " + noteTriple(scene_.ambient) +
                  " left out (Mitsuba has no ambient term)");
    }
    if (!scene_.environment && !isBlack(scene_.settings.background)) {
      notes_.note("render.background written as a constant emitter, which also lights the scene");
      open("<emitter type=\"constant\">");
      rgb("radiance", scene_.settings.background);
      close("</emitter>");
    }
  }

  // (7.3) as Mitsuba's inverse-square intensity I / d^2.
  Color intensity(const LightDesc& light, const std::string& label) {
    return light.color * lightScale_ *
           inverseSquareScale(scene_, light, label, "Mitsuba's point and spot lights", notes_);
  }

  void emitter(std::size_t index) {
    const LightDesc& light = scene_.lights[index];
    const std::string label = lightLabel(scene_, index);
    switch (light.type) {
      case LightType::Directional:
        open("<emitter type=\"directional\">");
        line("<vector name=\"direction\" value=\"" + triple(light.direction) + "\"/>");
        rgb("irradiance", light.color * lightScale_);
        close("</emitter>");
        return;
      case LightType::Point:
        open("<emitter type=\"point\">");
        line("<point name=\"position\" value=\"" + triple(light.position) + "\"/>");
        rgb("intensity", intensity(light, label));
        close("</emitter>");
        return;
      case LightType::Spot: {
        // Mitsuba's spot is full inside beam_width and falls off linearly in the angle to 0
        // at cutoff_angle.
        double cutoff = 0.0, beam = 0.0;
        if (light.spotFalloff == SpotFalloff::Cone) {
          cutoff = light.outerConeAngle;
          beam = light.innerConeAngle;
          notes_.note(label +
                      ": the cone's t^2 falloff written as Mitsuba's linear ramp in the "
                      "angle from the inner to the outer angle");
        } else if (light.spotExponent == 0.0) {
          cutoff = beam = kPi / 2.0;
        } else {
          // cos^p (7.4) as the ramp from the axis with the same half-intensity angle.
          const double half = spotExponentAngle(light.spotExponent, 0.5);
          cutoff = std::min(2.0 * half, kPi / 2.0);
          beam = 0.0;
          notes_.note(label + ": the book's cos^" + noteNumber(light.spotExponent) +
                      " falloff (7.4) written as Mitsuba's linear ramp to cutoff_angle " +
                      noteNumber(cutoff * 180.0 / kPi) + " with the same half-intensity angle");
        }
        const Color i = intensity(light, label);
        open("<emitter type=\"spot\">");
        line("<float name=\"cutoff_angle\" value=\"" + exactNumber(cutoff * 180.0 / kPi) + "\"/>");
        line("<float name=\"beam_width\" value=\"" + exactNumber(beam * 180.0 / kPi) + "\"/>");
        rgb("intensity", i);
        // The spot shines along its local +z.
        open("<transform name=\"to_world\">");
        const Vec3 up = std::abs(light.direction.y) < 0.9 ? Vec3(0, 1, 0) : Vec3(1, 0, 0);
        line("<lookat origin=\"" + triple(light.position) + "\" target=\"" +
             triple(light.position + light.direction) + "\" up=\"" + triple(up) + "\"/>");
        close("</transform>");
        close("</emitter>");
        return;
      }
    }
  }

  // The opaque part of a material: Lambert, Blinn-Phong, Cook-Torrance or glTF's model.
  void baseBsdf(const MaterialDesc& m, const std::string& label) {
    switch (m.model) {
      case BrdfModel::BlinnPhong:
      case BrdfModel::Phong:
        if (isBlack(m.specular)) {
          openBsdf("diffuse");
          rgb("reflectance", m.diffuse);
          close("</bsdf>");
          return;
        }
        {
          // The usual correspondence of a Blinn exponent m with a Beckmann slope (Walter et
          // al. 2007): alpha = sqrt(2 / (m + 2)).
          const double alpha = std::sqrt(2.0 / (m.shininess + 2.0));
          notes_.note(label + ": " + (m.model == BrdfModel::Phong ? "Phong" : "Blinn-Phong") +
                      " written as roughplastic (Beckmann alpha " + noteNumber(alpha) +
                      " from shininess " + noteNumber(m.shininess) +
                      ", a Fresnel-weighted highlight scaled by the specular colour)");
          openBsdf("roughplastic");
          line("<string name=\"distribution\" value=\"beckmann\"/>");
          line("<float name=\"alpha\" value=\"" + exactNumber(alpha) + "\"/>");
          rgb("diffuse_reflectance", m.diffuse);
          rgb("specular_reflectance", m.specular);
          close("</bsdf>");
        }
        return;
      case BrdfModel::CookTorrance: {
        // (7.53): k times the diffuse term plus 1 - k times the microfacet term, a blend; the
        // Fresnel term of a real index eta (7.70) per channel is a conductor's with k = 0.
        Color eta;
        for (int c = 0; c < 3; ++c) {
          const double s = std::sqrt(std::min(m.specular[c], 0.999));
          eta[c] = (1.0 + s) / (1.0 - s);
        }
        const bool anisotropic = m.roughnessX != m.roughnessY;
        notes_.note(label + ": Cook-Torrance written as a blend of diffuse and roughconductor " +
                    "(Beckmann, Smith's G instead of the V-groove G" +
                    (anisotropic ? ", alpha_u along Mitsuba's tangent" : "") + ")");
        const double k = m.diffuseFraction;
        const bool blend = k > 0.0 && k < 1.0;
        if (blend) {
          openBsdf("blendbsdf");
          line("<float name=\"weight\" value=\"" + exactNumber(1.0 - k) + "\"/>");
        }
        if (k > 0.0) {
          openBsdf("diffuse");
          rgb("reflectance", m.diffuse);
          close("</bsdf>");
        }
        if (k < 1.0) {
          openBsdf("roughconductor");
          line("<string name=\"distribution\" value=\"beckmann\"/>");
          if (anisotropic) {
            line("<float name=\"alpha_u\" value=\"" + exactNumber(m.roughnessX) + "\"/>");
            line("<float name=\"alpha_v\" value=\"" + exactNumber(m.roughnessY) + "\"/>");
          } else {
            line("<float name=\"alpha\" value=\"" + exactNumber(m.roughnessX) + "\"/>");
          }
          rgb("eta", eta);
          rgb("k", Color(0.0));
          close("</bsdf>");
        }
        if (blend) close("</bsdf>");
        return;
      }
      case BrdfModel::MetallicRoughness:
        noteMetallicRoughness(scene_, m, "Mitsuba's principled BSDF", notes_);
        openBsdf("principled");
        rgb("base_color", m.diffuse);
        line("<float name=\"metallic\" value=\"" + exactNumber(m.metallic) + "\"/>");
        line("<float name=\"roughness\" value=\"" + exactNumber(m.roughness) + "\"/>");
        close("</bsdf>");
        return;
    }
  }

  void material(std::size_t index) {
    const MaterialDesc& m = scene_.materials[index];
    const std::string label = materialLabel(m);
    if (m.hasMaps()) notes_.note(label + ": texture maps left out");
    if (m.alphaMode == AlphaMode::Mask) notes_.note(label + ": alpha mask left out");
    const std::string id = "material_" + std::to_string(index);
    line("<!-- material " + commentText(m.name) + " -->");
    // alphaMode blend: Mitsuba's mask BSDF is alpha x the BSDF's light + (1 - alpha) x the
    // light straight through, crossray's over-compositing. Its shadows pass 1 - alpha of the
    // light where crossray's blended casters stop it (alpha >= 0.5) or pass it all.
    const bool masked = m.alphaMode == AlphaMode::Blend;
    if (masked) {
      bsdfId_ = id;
      openBsdf("mask");
      line("<float name=\"opacity\" value=\"" + exactNumber(m.alpha) + "\"/>");
      notes_.note(label + ": alphaMode blend written as Mitsuba's mask BSDF (opacity " +
                  noteNumber(m.alpha) +
                  "); its shadows are partial where crossray's are all or nothing at alpha 0.5" +
                  (m.diffuseMap ? "; the diffuse map's alpha left out" : ""));
    }
    const std::string innerId = masked ? "" : id;
    if (!isBlack(m.transmission)) {
      notes_.note(label +
                  ": written as Mitsuba's dielectric (Fresnel-weighted reflection and "
                  "refraction; its diffuse, specular, mirror and transmission colours "
                  "left out)");
      bsdfId_ = innerId;
      openBsdf("dielectric");
      line("<float name=\"int_ior\" value=\"" + exactNumber(m.ior) + "\"/>");
      line("<float name=\"ext_ior\" value=\"1\"/>");
      close("</bsdf>");
      if (masked) close("</bsdf>");
      return;
    }
    // crossray's surfaces shade both sides (unless glTF culls back faces); Mitsuba's opaque
    // BSDFs are black from behind without twosided.
    bsdfId_ = innerId;
    if (m.doubleSided) {
      openBsdf("twosided");
    } else {
      notes_.note(label + ": culled back faces written as black ones");
    }
    const bool opaqueBlack =
        isBlack(m.diffuse) && isBlack(m.specular) && m.model != BrdfModel::MetallicRoughness;
    if (isBlack(m.mirror)) {
      baseBsdf(m, label);
    } else if (opaqueBlack) {
      // A pure mirror: Whitted's mirror ray times the mirror colour (6.90).
      conductor(m.mirror);
    } else {
      // The shading sum + mirror ray is additive; Mitsuba's blend weighs the two by w, 1 - w.
      const double w = maxComponent(m.mirror);
      notes_.note(label +
                  ": the mirror term added to the surface's shading written as "
                  "blendbsdf weight " +
                  noteNumber(w) + " (the shading scaled by " + noteNumber(1.0 - w) + ")");
      openBsdf("blendbsdf");
      line("<float name=\"weight\" value=\"" + exactNumber(w) + "\"/>");
      baseBsdf(m, label);
      conductor(m.mirror / w);
      close("</bsdf>");
    }
    if (m.doubleSided) close("</bsdf>");
    if (masked) close("</bsdf>");
  }

  void conductor(const Color& reflectance) {
    openBsdf("conductor");
    line("<string name=\"material\" value=\"none\"/>");
    rgb("specular_reflectance", reflectance);
    close("</bsdf>");
  }

  // One PLY file per mesh (shared by the objects that share it) or tessellated object.
  std::string meshFile(std::size_t index, const TriangleMesh& mesh, const std::string& kind) {
    const std::string name = meshFolder_ + std::to_string(index + 1) + "_" + kind + ".ply";
    files_.push_back({name, plyBytes(mesh)});
    return name;
  }

  void shape(std::size_t index) {
    const ObjectDesc& object = scene_.objects[index];
    const MaterialDesc& material = scene_.materials[object.material];
    const std::string label = objectLabel(scene_, index);
    const std::string id = "object_" + std::to_string(index + 1);
    const Mat4& m = object.objectToWorld.matrix();
    line("<!-- " + commentText(label) + " -->");
    const Shape* shape = object.shape.get();
    const auto* sphere = dynamic_cast<const Sphere*>(shape);
    const double scale = sphere ? uniformScale(m) : 0.0;
    if (sphere && scale > 0.0) {
      open("<shape type=\"sphere\" id=\"" + id + "\">");
      line("<point name=\"center\" value=\"" + triple(Vec3(m[3])) + "\"/>");
      line("<float name=\"radius\" value=\"" + exactNumber(sphere->radius() * scale) + "\"/>");
    } else if (const auto* disk = dynamic_cast<const Disk*>(shape)) {
      // Mitsuba's disk: the unit disk in z = 0, normal +z.
      open("<shape type=\"disk\" id=\"" + id + "\">");
      toWorld((object.objectToWorld * Transform::scale(Vec3(disk->radius(), disk->radius(), 1.0)))
                  .matrix());
    } else if (const auto* rectangle = dynamic_cast<const Rectangle*>(shape)) {
      // Mitsuba's rectangle: [-1, 1]^2 in z = 0, normal +z.
      open("<shape type=\"rectangle\" id=\"" + id + "\">");
      toWorld((object.objectToWorld *
               Transform::scale(Vec3(rectangle->width() / 2.0, rectangle->height() / 2.0, 1.0)))
                  .matrix());
    } else {
      std::string file;
      bool faceNormals = false;
      if (object.mesh) {
        const auto known = meshFiles_.find(object.mesh.get());
        file = known != meshFiles_.end() ? known->second : meshFile(index, *object.mesh, "mesh");
        meshFiles_.emplace(object.mesh.get(), file);
        faceNormals = object.mesh->normals.empty();
      } else {
        const int level = exportTessellationLevel(scene_, object, options_);
        const std::string kind(shape->typeName());
        if (!shape->isBounded()) {
          notes_.note(label +
                      ": the infinite plane written as its part under the camera's "
                      "view volume (to camera.far), tessellated");
        } else if (sphere) {
          notes_.note(label +
                      ": ellipsoid (a sphere under a non-uniform scale) tessellated at "
                      "level " +
                      std::to_string(level));
        } else if (kind != "box" && kind != "triangle") {
          // Flat shapes tessellate exactly; curved ones become chords.
          notes_.note(label + ": tessellated at level " + std::to_string(level));
        }
        file = meshFile(index, tessellations_.tessellate(scene_, object, level, label), kind);
      }
      open("<shape type=\"ply\" id=\"" + id + "\">");
      line("<string name=\"filename\" value=\"" + attributeText(file) + "\"/>");
      // Without normals crossray shades each triangle flat; Mitsuba would smooth them.
      if (faceNormals) line("<boolean name=\"face_normals\" value=\"true\"/>");
      toWorld(m);
    }
    line("<ref id=\"material_" + std::to_string(object.material) + "\"/>");
    if (!isBlack(material.emission)) {
      notes_.note(materialLabel(material) +
                  ": emission written as an area emitter, which also lights other objects");
      open("<emitter type=\"area\">");
      rgb("radiance", material.emission);
      close("</emitter>");
    }
    close("</shape>");
  }

  const SceneDesc& scene_;
  std::string mainName_;
  const ExportOptions& options_;
  ExportApproximations& notes_;
  std::string meshFolder_;
  double lightScale_ = 1.0;
  std::string xml_;
  int depth_ = 0;
  std::string bsdfId_;  // the id the next openBsdf writes
  std::vector<ExportedFile> files_;
  std::map<const TriangleMesh*, std::string> meshFiles_;
  ExportTessellations tessellations_;
};

}  // namespace

std::vector<ExportedFile> exportMitsuba(const SceneDesc& scene, const std::string& mainName,
                                        const ExportOptions& options,
                                        ExportApproximations& approximations) {
  return MitsubaWriter(scene, mainName, options, approximations).write();
}

}  // namespace crossray
