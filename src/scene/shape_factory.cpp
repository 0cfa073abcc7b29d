#include "scene/shape_factory.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <functional>
#include <limits>

#include "geometry/shapes/sphere.hpp"
#include "geometry/tangents.hpp"
#include "math/errors.hpp"
#include "scene/mesh_io.hpp"

#include "geometry/shapes/box.hpp"
#include "geometry/shapes/cylinder.hpp"
#include "geometry/shapes/cone.hpp"
#include "geometry/shapes/torus.hpp"
#include "geometry/shapes/disk.hpp"
#include "geometry/shapes/rectangle.hpp"
#include "geometry/shapes/triangle.hpp"

namespace crossray::scene_detail {

namespace {

enum class ShapeType { Sphere, Box, Cylinder, Cone, Torus, Disk, Rectangle, Triangle, Mesh };

struct KindRow {
  ShapeType type;
  ShapeKind kind;
};

// Parameters and their defaults are documented in docs/scene-format.md.
const std::vector<KindRow>& kindRows() {
  static const std::vector<KindRow> rows = {
      {ShapeType::Sphere, {"sphere", {"radius"}}},
      {ShapeType::Box, {"box", {"size"}}},
      {ShapeType::Cylinder, {"cylinder", {"radius", "height", "capped"}}},
      {ShapeType::Cone, {"cone", {"radius", "height", "capped"}}},
      {ShapeType::Torus, {"torus", {"major_radius", "minor_radius"}}},
      {ShapeType::Disk, {"disk", {"radius"}}},
      {ShapeType::Rectangle, {"rectangle", {"width", "height"}}},
      {ShapeType::Triangle, {"triangle", {"p0", "p1", "p2"}}},
      {ShapeType::Mesh, {"mesh", {"file", "positions", "indices", "normals", "uvs"}}},
  };
  return rows;
}

// Runs a shape constructor; its InputError names the parameter, we add the location.
ShapePtr construct(const Value& type, const std::function<ShapePtr()>& make) {
  try {
    return make();
  } catch (const InputError& e) {
    fail(type.location(), e.what());
  }
}

// A list of n-tuples written either nested ([[x, y, z], ...]) or flat ([x, y, z, ...]).
std::vector<Value> tuples(const Value& v, std::size_t n, const char* form) {
  if (!v.isSequence() || v.node().size() == 0) {
    v.fail(std::string("must be a non-empty list of ") + form + ", got " + v.describe());
  }
  std::vector<Value> items = v.elements();
  if (!items[0].isSequence()) {
    if (items.size() % n != 0) {
      v.fail("holds " + std::to_string(items.size()) + " numbers, not a multiple of " +
             std::to_string(n) + " (" + form + ")");
    }
    return items;
  }
  std::vector<Value> flat;
  flat.reserve(items.size() * n);
  for (const Value& item : items) {
    if (!item.isSequence() || item.node().size() != n) {
      item.fail(std::string("must be one of ") + form + ", got " + item.describe());
    }
    for (Value& x : item.elements()) flat.push_back(std::move(x));
  }
  return flat;
}

std::shared_ptr<const TriangleMesh> inlineMesh(Fields& f) {
  auto mesh = std::make_shared<TriangleMesh>();
  const std::vector<Value> p = tuples(f.require("positions"), 3, "[x, y, z] positions");
  const std::size_t count = p.size() / 3;
  if (count > std::numeric_limits<std::uint32_t>::max()) f.require("positions").fail("has too many vertices");
  for (std::size_t k = 0; k < count; ++k) {
    mesh->positions.emplace_back(p[3 * k].number(), p[3 * k + 1].number(), p[3 * k + 2].number());
  }
  const auto maxIndex = static_cast<long long>(count) - 1;
  const std::vector<Value> t = tuples(f.require("indices"), 3, "[i, j, k] triangles");
  for (std::size_t k = 0; k < t.size(); k += 3) {
    mesh->triangles.push_back({static_cast<std::uint32_t>(t[k].integer(0, maxIndex)),
                               static_cast<std::uint32_t>(t[k + 1].integer(0, maxIndex)),
                               static_cast<std::uint32_t>(t[k + 2].integer(0, maxIndex))});
  }
  if (const auto v = f.get("normals")) {
    const std::vector<Value> n = tuples(*v, 3, "[x, y, z] normals");
    if (n.size() / 3 != count) {
      v->fail("has " + std::to_string(n.size() / 3) + " normals for " + std::to_string(count) +
              " positions; they must match one to one");
    }
    for (std::size_t k = 0; k < count; ++k) {
      const Vec3 normal(n[3 * k].number(), n[3 * k + 1].number(), n[3 * k + 2].number());
      const double len = glm::length(normal);
      if (!(len > 0.0) || !std::isfinite(len)) {
        n[3 * k].fail("starts a zero-length normal (normal " + std::to_string(k) + ")");
      }
      mesh->normals.push_back(normal / len);
    }
  }
  if (const auto v = f.get("uvs")) {
    const std::vector<Value> uv = tuples(*v, 2, "[u, v] pairs");
    if (uv.size() / 2 != count) {
      v->fail("has " + std::to_string(uv.size() / 2) + " uvs for " + std::to_string(count) +
              " positions; they must match one to one");
    }
    for (std::size_t k = 0; k < count; ++k) {
      mesh->uvs.emplace_back(uv[2 * k].number(), uv[2 * k + 1].number());
    }
  }
  addVertexTangents(*mesh);  // the tangent frame both pipelines interpolate
  return mesh;
}

std::shared_ptr<const TriangleMesh> mesh(Fields& f, MeshCache& meshes) {
  if (const auto file = f.get("file")) {
    for (const char* other : {"positions", "indices", "normals", "uvs"}) {
      if (f.get(other)) {
        fail(f.keyLocation(other), "key '" + std::string(other) +
                                       "' cannot be combined with 'file' (a mesh comes from "
                                       "a file or from inline arrays)");
      }
    }
    return meshes.load(*file);
  }
  if (!f.has("positions")) {
    fail(f.location(), f.what() + " needs either 'file' or 'positions' and 'indices'");
  }
  return inlineMesh(f);
}

}  // namespace

std::shared_ptr<const TriangleMesh> MeshCache::load(const Value& fileValue) {
  namespace fs = std::filesystem;
  const std::string given = fileValue.string();
  fs::path path(given);
  if (path.is_relative()) path = fileValue.file().dir / path;
  const std::string shown = path.lexically_normal().string();
  std::error_code ec;
  const fs::path canonical = fs::weakly_canonical(path, ec);
  const std::string key = ec ? shown : canonical.string();
  if (const auto it = meshes_.find(key); it != meshes_.end()) return it->second;

  std::string ext = path.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (ext != ".obj" && ext != ".ply") {
    fileValue.fail("must name an .obj or .ply file, got \"" + given + "\"");
  }
  std::string bytes;
  try {
    bytes = readFileLimited(shown, kMaxMeshFileBytes, "mesh file");
  } catch (const InputError& e) {
    fileValue.fail(std::string("cannot be loaded: ") + e.what());
  }
  std::shared_ptr<const TriangleMesh> mesh;
  try {
    TriangleMesh parsed = ext == ".obj" ? parseObj(bytes, shown) : parsePly(bytes, shown);
    addVertexTangents(parsed);  // the tangent frame both pipelines interpolate
    mesh = std::make_shared<const TriangleMesh>(std::move(parsed));
  } catch (const InputError& e) {
    // The mesh file's own location comes first: that is where the mistake is.
    throw InputError(std::string(e.what()) + " (mesh file named at " +
                     fileValue.location().str() + ")");
  }
  meshes_.emplace(key, mesh);
  files_.push_back(shown);
  return mesh;
}

const std::vector<ShapeKind>& shapeKinds() {
  static const std::vector<ShapeKind> kinds = [] {
    std::vector<ShapeKind> out;
    for (const KindRow& row : kindRows()) out.push_back(row.kind);
    return out;
  }();
  return kinds;
}

Geometry makeGeometry(const Value& type, Fields& f, MeshCache& meshes) {
  const std::string name = type.string();
  const KindRow* row = nullptr;
  std::vector<std::string> names;
  for (const KindRow& r : kindRows()) {
    if (r.kind.name == name) row = &r;
    names.emplace_back(r.kind.name);
  }
  if (!row) {
    std::string list;
    for (const std::string& n : names) list += (list.empty() ? "" : ", ") + n;
    type.fail("must be one of " + list + "; got '" + name + "'" + didYouMean(name, names));
  }

  switch (row->type) {
    case ShapeType::Sphere: {
      const double radius = f.positive("radius", 1.0);
      return {construct(type, [&] { return std::make_shared<Sphere>(radius); }), nullptr};
    }
    case ShapeType::Box: {
      Vec3 size(1.0);
      if (const auto v = f.get("size")) {
        size = v->vec3();
        if (!(size.x > 0.0 && size.y > 0.0 && size.z > 0.0)) {
          v->fail("components must be positive, got [" + formatNumber(size.x) + ", " +
                  formatNumber(size.y) + ", " + formatNumber(size.z) + "]");
        }
      }
      // (6.62): the box spans [0, size.x] x [0, size.y] x [0, size.z].
      return {construct(type, [&] { return std::make_shared<Box>(size.x, size.y, size.z); }),
              nullptr};
    }
    case ShapeType::Cylinder: {
      const double radius = f.positive("radius", 1.0);
      const double height = f.positive("height", 1.0);
      const bool capped = f.boolean("capped", true);
      return {construct(type, [&] { return std::make_shared<Cylinder>(radius, height, capped); }),
              nullptr};
    }
    case ShapeType::Cone: {
      const double radius = f.positive("radius", 1.0);
      const double height = f.positive("height", 1.0);
      const bool capped = f.boolean("capped", true);
      return {construct(type, [&] { return std::make_shared<Cone>(radius, height, capped); }),
              nullptr};
    }
    case ShapeType::Torus: {
      const double major = f.positive("major_radius", 1.0);
      const double minor = f.positive("minor_radius", 0.25);
      return {construct(type, [&] { return std::make_shared<Torus>(major, minor); }), nullptr};
    }
    case ShapeType::Disk: {
      const double radius = f.positive("radius", 1.0);
      return {construct(type, [&] { return std::make_shared<Disk>(radius); }), nullptr};
    }
    case ShapeType::Rectangle: {
      const double width = f.positive("width", 1.0);
      const double height = f.positive("height", 1.0);
      return {construct(type, [&] { return std::make_shared<Rectangle>(width, height); }),
              nullptr};
    }
    case ShapeType::Triangle: {
      const Vec3 p0 = f.require("p0").vec3();
      const Vec3 p1 = f.require("p1").vec3();
      const Vec3 p2 = f.require("p2").vec3();
      return {construct(type, [&] { return std::make_shared<Triangle>(p0, p1, p2); }), nullptr};
    }
    case ShapeType::Mesh:
      return {nullptr, mesh(f, meshes)};
  }
  type.fail("is not a shape");  // unreachable: every ShapeType is handled above
}

std::string explainShapeKey(std::string_view shape, const std::string& key) {
  std::vector<std::string_view> takers;
  std::string own;
  for (const ShapeKind& kind : shapeKinds()) {
    const bool takes = std::find(kind.parameters.begin(), kind.parameters.end(), key) !=
                       kind.parameters.end();
    if (takes) takers.push_back(kind.name);
    if (kind.name == shape) {
      for (std::string_view p : kind.parameters) own += (own.empty() ? "" : ", ") + std::string(p);
    }
  }
  if (takers.empty()) return "";
  std::string out = "does not apply to shape '" + std::string(shape) + "' (it takes: " + own +
                    "; '" + key + "' belongs to ";
  for (std::size_t k = 0; k < takers.size(); ++k) {
    out += (k ? ", " : "") + std::string(takers[k]);
  }
  return out + ")";
}

}  // namespace crossray::scene_detail
