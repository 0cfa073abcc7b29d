// POV-Ray 3.7 scene description language (docs/export.md, "POV-Ray 3.7").
//
// Handedness: POV-Ray's frame is left-handed (x right, y up, z into the screen). Every world
// point and vector is written mirrored in z, P_pov = F P with F = diag(1, 1, -1): an object's
// matrix is F M (M its object-to-world transform), and the camera and lights are mirrored the
// same way, so the image POV-Ray renders is crossray's, not its mirror image.
#include <algorithm>
#include <cmath>
#include <sstream>
#include <string>
#include <string_view>
#include <vector>

#include "export/export_common.hpp"
#include "export/export_formats.hpp"
#include "geometry/shapes/box.hpp"
#include "geometry/shapes/cone.hpp"
#include "geometry/shapes/cylinder.hpp"
#include "geometry/shapes/disk.hpp"
#include "geometry/shapes/plane.hpp"
#include "geometry/shapes/rectangle.hpp"
#include "geometry/shapes/sphere.hpp"
#include "geometry/shapes/torus.hpp"
#include "geometry/shapes/triangle.hpp"

namespace crossray {

namespace {

std::string vec(const Vec3& v) {
  std::string text = "<";
  text.append(exactNumber(v.x))
      .append(", ")
      .append(exactNumber(v.y))
      .append(", ")
      .append(exactNumber(v.z));
  return text.append(">");
}

std::string rgb(const Vec3& c) { return "rgb " + vec(c); }

// crossray's world to POV-Ray's (the mirror in z above).
Vec3 mirrored(const Vec3& v) { return {v.x, v.y, -v.z}; }

// The comment line before each light and object: "object 3 'ring'" (1 + its index, its name
// on one line). The peer tests name the id variant's objects from these lines
// (tools/peers/common.py, object_names), so their form stays as it is.
std::string commentLine(std::string_view what, std::size_t index, const std::string& name) {
  std::string text = "// ";
  text.append(what).append(" ").append(std::to_string(index + 1));
  if (!name.empty()) text.append(" '").append(oneLine(name)).append("'");
  return text.append("\n");
}

bool isGrey(const Color& c) { return c.x == c.y && c.y == c.z; }

// POV-Ray's `matrix` of F * m * objectFrame: POV-Ray multiplies row vectors (P' = P A), so its
// twelve numbers are the columns of the upper 3x3 of the column-vector matrix, then the
// translation; glm stores exactly those columns.
std::string povMatrix(const Mat4& m) {
  Mat4 flip(1.0);
  flip[2][2] = -1.0;
  const Mat4 a = flip * m;
  std::string text = "matrix <";
  for (int column = 0; column < 4; ++column) {
    for (int row = 0; row < 3; ++row) {
      text += exactNumber(a[column][row]);
      if (column < 3 || row < 2) text += ", ";
    }
  }
  return text + ">";
}

// POV-Ray's torus lies in its xz-plane around y, crossray's in xy around z: swapping y and z
// (a reflection, which the torus does not see) takes one to the other.
Mat4 torusFrame() {
  Mat4 swap(0.0);
  swap[0][0] = 1.0;
  swap[1][2] = 1.0;
  swap[2][1] = 1.0;
  swap[3][3] = 1.0;
  return swap;
}

void writeMesh2(std::ostringstream& out, const TriangleMesh& mesh) {
  out << "mesh2 {\n  vertex_vectors { " << mesh.positions.size();
  for (const Vec3& p : mesh.positions) out << ",\n    " << vec(p);
  out << " }\n";
  if (!mesh.normals.empty()) {
    out << "  normal_vectors { " << mesh.normals.size();
    for (const Vec3& n : mesh.normals) out << ",\n    " << vec(n);
    out << " }\n";
  }
  out << "  face_indices { " << mesh.triangles.size();
  for (const auto& t : mesh.triangles)
    out << ",\n    <" << t[0] << ", " << t[1] << ", " << t[2] << ">";
  out << " }\n";
}

// The object's geometry, opened but not closed (the caller adds texture, matrix and "}").
// Returns the object-space frame its primitive needs before the object's own transform.
Mat4 writeGeometry(std::ostringstream& out, const SceneDesc& scene, const ObjectDesc& object,
                   const std::string& label, const ExportOptions& options,
                   ExportTessellations& tessellations, ExportApproximations& approximations) {
  if (object.mesh) {
    writeMesh2(out, *object.mesh);
    return Mat4(1.0);
  }
  const Shape& shape = *object.shape;
  if (const auto* s = dynamic_cast<const Sphere*>(&shape)) {
    out << "sphere { <0, 0, 0>, " << exactNumber(s->radius()) << "\n";
  } else if (const auto* b = dynamic_cast<const Box*>(&shape)) {
    out << "box { <0, 0, 0>, " << vec(b->size()) << "\n";  // corner at the origin (6.62)
  } else if (const auto* c = dynamic_cast<const Cylinder*>(&shape)) {
    out << "cylinder { <0, 0, 0>, <0, 0, " << exactNumber(c->height()) << ">, "
        << exactNumber(c->radius()) << (c->capped() ? "" : " open") << "\n";
  } else if (const auto* k = dynamic_cast<const Cone*>(&shape)) {
    out << "cone { <0, 0, 0>, " << exactNumber(k->radius()) << ", <0, 0, "
        << exactNumber(k->height()) << ">, 0" << (k->capped() ? "" : " open") << "\n";
  } else if (const auto* t = dynamic_cast<const Torus*>(&shape)) {
    out << "torus { " << exactNumber(t->majorRadius()) << ", " << exactNumber(t->minorRadius())
        << "\n";
    return torusFrame();
  } else if (const auto* d = dynamic_cast<const Disk*>(&shape)) {
    out << "disc { <0, 0, 0>, <0, 0, 1>, " << exactNumber(d->radius()) << "\n";
  } else if (const auto* r = dynamic_cast<const Rectangle*>(&shape)) {
    const double x = r->width() / 2.0;
    const double y = r->height() / 2.0;
    out << "polygon { 5, " << vec({-x, -y, 0.0}) << ", " << vec({x, -y, 0.0}) << ", "
        << vec({x, y, 0.0}) << ", " << vec({-x, y, 0.0}) << ", " << vec({-x, -y, 0.0}) << "\n";
  } else if (const auto* tri = dynamic_cast<const Triangle*>(&shape)) {
    out << "triangle { " << vec(tri->vertex(0)) << ", " << vec(tri->vertex(1)) << ", "
        << vec(tri->vertex(2)) << "\n";
  } else if (dynamic_cast<const Plane*>(&shape)) {
    out << "plane { <0, 0, 1>, 0\n";
  } else {
    const int level = exportTessellationLevel(scene, object, options);
    approximations.note(label + ": shape '" + std::string(shape.typeName()) +
                        "' has no POV-Ray primitive; written as a mesh2 at tessellation level " +
                        std::to_string(level));
    writeMesh2(out, tessellations.tessellate(scene, object, level, label));
  }
  return Mat4(1.0);
}

// A Blinn-Phong exponent for a Beckmann RMS slope m: the two lobes have the same curvature at
// their peak when the exponent is 2 / m^2 - 2 (the usual correspondence), at least 1.
double blinnExponentForBeckmann(double m) { return std::max(1.0, 2.0 / (m * m) - 2.0); }

double mean(const Color& c) { return (c.x + c.y + c.z) / 3.0; }

// `finish` and `pigment` of a material (docs/export.md has the correspondence with (7.28)).
std::string texture(const SceneDesc& scene, const MaterialDesc& material,
                    ExportApproximations& approximations) {
  const std::string label = materialLabel(material);
  const bool normalized = scene.settings.lambert == LambertNormalization::Normalized;
  // POV-Ray's diffuse: pigment x diffuse x (N.L)^brilliance, brilliance 1; 1/pi for the
  // normalized Lambert term.
  double diffuseFactor = normalized ? 1.0 / kPi : 1.0;
  Color pigment = material.diffuse;
  double specular = 0.0;
  double exponent = 1.0;
  bool phong = false;
  switch (material.model) {
    case BrdfModel::BlinnPhong:
    case BrdfModel::Phong:
      specular = isGrey(material.specular) ? material.specular.x : mean(material.specular);
      exponent = material.shininess;
      phong = material.model == BrdfModel::Phong;
      if (!isGrey(material.specular)) {
        approximations.note(label + ": specular colour " + noteTriple(material.specular) +
                            " written as its mean " + noteNumber(specular) +
                            " (POV-Ray's specular is one number)");
      }
      break;
    case BrdfModel::CookTorrance:
      // (7.53): k D diffuse; the lobe as Blinn's with the same peak curvature and height S.
      diffuseFactor *= material.diffuseFraction;
      specular = (1.0 - material.diffuseFraction) * mean(material.specular);
      exponent = blinnExponentForBeckmann(0.5 * (material.roughnessX + material.roughnessY));
      approximations.note(label + ": Cook-Torrance written as Blinn's specular with exponent " +
                          noteNumber(exponent) + " (POV-Ray has no microfacet model)");
      break;
    case BrdfModel::MetallicRoughness: {
      pigment = material.diffuse * (1.0 - material.metallic);
      specular = 0.04 * (1.0 - material.metallic) + mean(material.diffuse) * material.metallic;
      const double alpha = std::max(0.01, material.roughness * material.roughness);
      exponent = blinnExponentForBeckmann(alpha);
      // The glTF BRDF's diffuse is Lambert over pi whatever `lambert`.
      if (usesGltfBrdf(material)) diffuseFactor = 1.0 / kPi;
      noteMetallicRoughness(scene, material,
                            "Blinn's specular with exponent " + noteNumber(exponent) +
                                " (POV-Ray has no microfacet model)",
                            approximations);
      break;
    }
  }
  // The unlit terms E + D A: POV-Ray's pigment x (ambient x ambient_light + emission), with
  // ambient 1 and ambient_light A, so emission = E / D per channel. A black diffuse colour
  // reflects nothing: the pigment is then E itself, with emission 1, ambient 0 and diffuse 0.
  Color emission(0.0);
  double ambient = 1.0;
  if (pigment == Color(0.0) && material.emission != Color(0.0)) {
    pigment = material.emission;
    emission = Color(1.0);
    ambient = 0.0;
    diffuseFactor = 0.0;
  }
  for (int i = 0; i < 3 && ambient > 0.0; ++i) {
    if (material.emission[i] == 0.0) continue;
    if (pigment[i] > 0.0) {
      emission[i] = material.emission[i] / pigment[i];
    } else {
      approximations.note(label +
                          ": emission in a channel whose diffuse colour is 0 is lost "
                          "(POV-Ray's emission multiplies the pigment)");
    }
  }
  if (material.hasMaps()) {
    approximations.note(label + ": texture maps are not exported (flat colours)");
  }
  const bool glass = material.transmission != Color(0.0);
  // alphaMode blend: POV-Ray's transmit T lets T of the light behind through and scales the
  // pigment's own light by 1 - T, over-compositing with T = 1 - alpha.
  const bool blended = material.alphaMode == AlphaMode::Blend && !glass;
  if (blended) {
    approximations.note(label + ": alphaMode blend written as transmit " +
                        exactNumber(1.0 - material.alpha) +
                        "; POV-Ray's shadows pass that much light where crossray's are all or "
                        "nothing at alpha 0.5, and its highlights and reflection are not scaled "
                        "by alpha");
  } else if (material.alphaMode != AlphaMode::Opaque || material.alpha < 1.0) {
    approximations.note(label + ": alpha is not exported (opaque)");
  }
  if (!material.doubleSided) {
    approximations.note(label + ": single-sided; POV-Ray draws both sides");
  }

  std::ostringstream out;
  out << "texture {\n    pigment { ";
  if (glass) {
    // All the light that is not reflected goes through: transmit 1, so the pigment adds no
    // diffuse or ambient light, which matches crossray's glass only where D and E are 0.
    out << "rgbt <" << exactNumber(pigment.x) << ", " << exactNumber(pigment.y) << ", "
        << exactNumber(pigment.z) << ", 1>";
  } else if (blended) {
    out << "rgbt <" << exactNumber(pigment.x) << ", " << exactNumber(pigment.y) << ", "
        << exactNumber(pigment.z) << ", " << exactNumber(1.0 - material.alpha) << ">";
  } else {
    out << rgb(pigment);
  }
  out << " }\n    finish {\n      ambient " << exactNumber(ambient) << " diffuse "
      << exactNumber(diffuseFactor) << " brilliance 1";
  if (emission != Color(0.0)) out << " emission " << rgb(emission);
  out << "\n";
  if (specular > 0.0) {
    if (phong) {
      out << "      phong " << exactNumber(specular) << " phong_size " << exactNumber(exponent)
          << "\n";
    } else {
      // POV-Ray's specular is S (N.H)^(1 / roughness): roughness = 1 / m (7.8).
      out << "      specular " << exactNumber(specular) << " roughness "
          << exactNumber(1.0 / exponent) << "\n";
    }
  }
  if (glass) {
    if (!isGrey(material.transmission) || material.transmission.x != 1.0 ||
        material.diffuse != Color(0.0) || material.mirror != Color(0.0)) {
      approximations.note(label + ": transmission " + noteTriple(material.transmission) +
                          " with diffuse or mirror written as POV-Ray's transmit 1 with Fresnel "
                          "reflection (exact only for transmission 1, diffuse 0, mirror 0)");
    }
    // Fresnel (7.68) splits the light between the reflected and the refracted ray; with
    // conserve_energy POV-Ray weights the refracted ray by 1 - F, as crossray does.
    out << "      reflection { 0, 1 fresnel on }\n      conserve_energy\n";
  } else if (material.mirror != Color(0.0)) {
    out << "      reflection { " << rgb(material.mirror) << " }\n";
  }
  out << "    }\n  }\n";
  if (glass) out << "  interior { ior " << exactNumber(material.ior) << " }\n";
  return out.str();
}

// The Ids variant's unlit colour: red the object id / 255, green crossray's Z over the depth
// range: the distance from the eye (perspective) or from the eye's plane along the view axis
// (orthographic), in POV-Ray's (mirrored) world. A texture after the object's matrix is not
// transformed by it.
std::string idTexture(std::size_t index, const CameraDesc& camera, double depthRange) {
  const Vec3 eye = mirrored(camera.eye);
  std::string distance;
  if (camera.projection == Projection::Perspective) {
    distance = "sqrt(pow(x - (" + exactNumber(eye.x) + "), 2) + pow(y - (" + exactNumber(eye.y) +
               "), 2) + pow(z - (" + exactNumber(eye.z) + "), 2))";
  } else {
    const Vec3 axis = mirrored(glm::normalize(camera.lookAt - camera.eye));
    distance = "(x - (" + exactNumber(eye.x) + ")) * " + exactNumber(axis.x) + " + (y - (" +
               exactNumber(eye.y) + ")) * " + exactNumber(axis.y) + " + (z - (" +
               exactNumber(eye.z) + ")) * " + exactNumber(axis.z);
  }
  const std::string red = std::to_string(index + 1) + " / 255";
  std::ostringstream out;
  out << "texture {\n    pigment {\n      function { (" << distance << ") / "
      << exactNumber(depthRange) << " }\n      color_map { [0 rgb <" << red << ", 0, 0>] [1 rgb <"
      << red << ", 1, 0>] }\n    }\n    finish { ambient 1 diffuse 0 }\n  }\n";
  return out.str();
}

// crossray's primary rays end at the far plane (view depth `far`); POV-Ray's go on. The id
// variant clips an unbounded object there, to the half-space axis . (P - eye) < far.
std::string farClip(const CameraDesc& camera) {
  const Vec3 eye = mirrored(camera.eye);
  const Vec3 axis = mirrored(glm::normalize(camera.lookAt - camera.eye));
  return "  clipped_by { plane { " + vec(axis) + ", " +
         exactNumber(camera.farPlane + glm::dot(axis, eye)) + " } }\n";
}

// World bounds of the bounded objects (a directional light sits outside them; the depth
// variant's range reaches their far corner).
Bounds3 sceneBounds(const SceneDesc& scene) {
  Bounds3 bounds;
  for (const ObjectDesc& object : scene.objects) {
    const Bounds3 local = object.mesh ? object.mesh->bounds() : object.shape->bounds();
    if (!local.finite() || local.empty()) continue;
    for (int corner = 0; corner < 8; ++corner) {
      const Vec3 p((corner & 1) ? local.upper.x : local.lower.x,
                   (corner & 2) ? local.upper.y : local.lower.y,
                   (corner & 4) ? local.upper.z : local.lower.z);
      bounds.extend(object.objectToWorld.point(p));
    }
  }
  if (bounds.empty()) bounds.extend(Vec3(0.0));
  return bounds;
}

// POV-Ray's fading: 2 / (1 + (d / fade_distance)^fade_power). Exact for (7.3) when only kc
// and one of kl (power 1) or kq (power 2) are non-zero: 2 D^p / (D^p + d^p) times C0 / (2 kc)
// is C0 / (kc + k_p d^p) for D^p = kc / k_p.
std::string fading(const LightDesc& light, const std::string& label, Color& color,
                   ExportApproximations& approximations) {
  const double kc = light.attenuation.x;
  const double kl = light.attenuation.y;
  const double kq = light.attenuation.z;
  if (kl == 0.0 && kq == 0.0) {
    color /= kc;
    return "";
  }
  const int power = kq > 0.0 ? 2 : 1;
  const double kp = power == 2 ? kq : kl;
  if (kc == 0.0 || (kl > 0.0 && kq > 0.0)) {
    approximations.note(label + ": attenuation " + noteTriple(light.attenuation) +
                        " written as POV-Ray's fade with power " + std::to_string(power) +
                        " (exact only for kc > 0 with one of kl, kq)");
  }
  // kc = 0: a fade distance of 1e-3 over the unit distance, the inverse power law beyond it.
  const double kcUsed = kc > 0.0 ? kc : kp * std::pow(1e-3, power);
  color /= 2.0 * kcUsed;
  return "  fade_distance " + exactNumber(std::pow(kcUsed / kp, 1.0 / power)) + " fade_power " +
         std::to_string(power) + "\n";
}

void writeLights(std::ostringstream& out, const SceneDesc& scene,
                 ExportApproximations& approximations) {
  // render.shadows off: lights that cast no shadows.
  const std::string end = scene.settings.shadows ? "}\n" : "  shadowless\n}\n";
  const Bounds3 bounds = sceneBounds(scene);
  const Vec3 centre = 0.5 * (bounds.lower + bounds.upper);
  const double radius = 0.5 * glm::length(bounds.upper - bounds.lower);
  for (std::size_t i = 0; i < scene.lights.size(); ++i) {
    const LightDesc& light = scene.lights[i];
    const std::string label = lightLabel(scene, i);
    out << commentLine("light", i, light.name);
    Color color = light.color;
    if (light.type == LightType::Directional) {
      // Parallel light from outside every bounded object, so each can shadow.
      const Vec3 from = centre - light.direction * (2.0 * radius + 1.0);
      out << "light_source {\n  " << vec(mirrored(from)) << ", " << rgb(color)
          << "\n  parallel point_at " << vec(mirrored(centre)) << "\n"
          << end;
      continue;
    }
    const std::string fade = fading(light, label, color, approximations);
    out << "light_source {\n  " << vec(mirrored(light.position)) << ", " << rgb(color) << "\n"
        << fade;
    if (light.type == LightType::Spot) {
      // POV-Ray's spot: cos^tightness times a cubic spline in the cosine from falloff to
      // radius (1 inside radius). radius = falloff = 90 degrees leaves cos^p, (7.4) exactly.
      out << "  spotlight point_at " << vec(mirrored(light.position + light.direction)) << "\n";
      if (light.spotFalloff == SpotFalloff::Exponent) {
        out << "  radius 90 falloff 90 tightness " << exactNumber(light.spotExponent) << "\n";
      } else {
        approximations.note(label +
                            ": the cone's t^2 falloff written as POV-Ray's spline "
                            "(3 - 2t) t^2 between the same angles");
        out << "  radius " << exactNumber(light.innerConeAngle * 180.0 / kPi) << " falloff "
            << exactNumber(light.outerConeAngle * 180.0 / kPi) << " tightness 0\n";
      }
    }
    out << end;
  }
}

void writeCamera(std::ostringstream& out, const SceneDesc& scene) {
  const CameraDesc& c = scene.camera;
  const double aspect = double(scene.film.width) / double(scene.film.height);
  out << "camera {\n";
  if (c.projection == Projection::Perspective) {
    // `angle` is the horizontal field of view across `right`, crossray's horizontal_fov (5.27).
    out << "  perspective\n  location " << vec(mirrored(c.eye)) << "\n  right x * "
        << exactNumber(aspect) << "\n  up y\n  sky " << vec(mirrored(c.up)) << "\n  angle "
        << exactNumber(c.horizontalFov * 180.0 / kPi) << "\n";
  } else {
    const double width = 2.0 * c.orthoHalfWidth;
    out << "  orthographic\n  location " << vec(mirrored(c.eye)) << "\n  right x * "
        << exactNumber(width) << "\n  up y * " << exactNumber(width / aspect) << "\n  sky "
        << vec(mirrored(c.up)) << "\n";
  }
  out << "  look_at " << vec(mirrored(c.lookAt)) << "\n}\n\n";
}

// The largest distance from the eye to an object: the id variant's depth range.
double depthRange(const SceneDesc& scene) {
  const Bounds3 b = sceneBounds(scene);
  double range = 0.0;
  for (int corner = 0; corner < 8; ++corner) {
    const Vec3 p((corner & 1) ? b.upper.x : b.lower.x, (corner & 2) ? b.upper.y : b.lower.y,
                 (corner & 4) ? b.upper.z : b.lower.z);
    range = std::max(range, glm::length(p - scene.camera.eye));
  }
  // An unbounded object (the plane) is seen up to the far plane, where primary rays end.
  const bool unbounded =
      std::any_of(scene.objects.begin(), scene.objects.end(),
                  [](const ObjectDesc& o) { return o.shape && !o.shape->isBounded(); });
  if (unbounded) range = std::max(range, scene.camera.farPlane);
  // A power of two above it, so the range itself is exact in the file.
  return std::exp2(std::ceil(std::log2(std::max(range, 1.0))));
}

}  // namespace

std::vector<ExportedFile> exportPovRay(const SceneDesc& scene, const std::string& mainName,
                                       const ExportOptions& options,
                                       ExportApproximations& approximations) {
  const bool beauty = options.variant == ExportVariant::Beauty;
  std::ostringstream out;
  out << "// " << oneLine(mainName) << ": a crossray scene in POV-Ray 3.7 (docs/export.md)";
  if (!beauty) out << ", object ids: rgb <id / 255, distance / CrossrayDepthRange, 0>";
  out << "\n// POV-Ray is left-handed: every z is negated (x and y kept).\n"
      << "// Render: povray +I" << oneLine(mainName) << " +W" << scene.film.width << " +H"
      << scene.film.height;
  // n x n samples per pixel (+AM1 +Rn) for the film's n^2; one, at the pixel centre, is -A.
  const long grid = std::lround(std::sqrt(double(scene.film.samplesPerPixel)));
  if (!beauty) {
    out << " -A +FN16 File_Gamma=1.0";
  } else if (grid > 1) {
    out << " +A0.0 +AM1 +R" << grid;
  } else {
    out << " -A";
  }
  out << "\n#version 3.7;\n\n";
  const double range = depthRange(scene);
  if (!beauty) {
    out << "// Green: the distance from the eye over CrossrayDepthRange (write 16 bits: +FN16).\n"
        << "#declare CrossrayDepthRange = " << exactNumber(range) << ";\n\n";
  }
  out << "global_settings {\n  assumed_gamma 1.0\n";
  if (beauty) {
    // The camera ray + max_depth bounces; adc_bailout is crossray's ray_weight_cutoff.
    out << "  max_trace_level " << scene.settings.maxDepth + 1 << "\n  adc_bailout "
        << exactNumber(scene.settings.rayWeightCutoff) << "\n  ambient_light " << rgb(scene.ambient)
        << "\n";
  } else {
    out << "  max_trace_level 1\n  ambient_light rgb 1\n";
  }
  out << "}\n\n";
  if (beauty) {
    if (scene.environment) {
      approximations.note(
          "the environment is not exported (POV-Ray's background is "
          "render.background)");
    }
    const bool anyGlass =
        std::any_of(scene.objects.begin(), scene.objects.end(), [&](const ObjectDesc& o) {
          return scene.materials[o.material].transmission != Color(0.0);
        });
    if (anyGlass) {
      approximations.note(
          "shadows through transmissive objects are POV-Ray's, filtered by "
          "the transmit colour, not render.transmissive_shadows");
    }
    out << "background { " << rgb(scene.settings.background) << " }\n\n";
  } else {
    out << "background { rgb 0 }\n\n";
  }
  writeCamera(out, scene);
  if (beauty) {
    writeLights(out, scene, approximations);
    out << "\n";
  }

  std::vector<std::string> textures(scene.materials.size());
  const std::vector<bool> used = usedMaterials(scene);
  for (std::size_t i = 0; beauty && i < scene.materials.size(); ++i) {
    if (used[i]) textures[i] = texture(scene, scene.materials[i], approximations);
  }
  ExportTessellations tessellations;
  for (std::size_t i = 0; i < scene.objects.size(); ++i) {
    const ObjectDesc& object = scene.objects[i];
    const std::string label = objectLabel(scene, i);
    out << commentLine("object", i, object.name);
    const Mat4 frame =
        writeGeometry(out, scene, object, label, options, tessellations, approximations);
    const Mat4 m = object.objectToWorld.matrix() * frame;
    if (beauty) {
      out << "  " << textures[object.material] << "  " << povMatrix(m) << "\n}\n";
    } else {
      out << "  " << povMatrix(m) << "\n";
      if (object.shape && !object.shape->isBounded()) out << farClip(scene.camera);
      out << "  " << idTexture(i, scene.camera, range) << "}\n";
    }
  }
  return {ExportedFile{mainName, out.str()}};
}

}  // namespace crossray
