#include "scene/transform_reader.hpp"

#include <functional>

#include "math/errors.hpp"

namespace crossray::scene_detail {

namespace {

// A Transform factory's InputError (singular, not finite, zero axis) at the step's value.
Transform checked(const Value& v, const std::function<Transform()>& make) {
  try {
    return make();
  } catch (const InputError& e) { v.fail(std::string("gives an invalid transform: ") + e.what()); }
}

Transform matrixStep(const Value& v) {
  std::vector<double> entries;
  if (v.isSequence() && v.node().size() == 16) {
    for (const Value& e : v.elements()) entries.push_back(e.number());
  } else if (v.isSequence() && v.node().size() == 4) {
    for (const Value& row : v.elements()) {
      if (!row.isSequence() || row.node().size() != 4) {
        row.fail("must be a row of 4 numbers, got " + row.describe());
      }
      for (const Value& e : row.elements()) entries.push_back(e.number());
    }
  } else {
    v.fail("must be 16 numbers or 4 rows of 4 numbers (row-major), got " + v.describe());
  }
  Mat4 m;
  for (int r = 0; r < 4; ++r) {
    for (int c = 0; c < 4; ++c) m[c][r] = entries[std::size_t(4 * r + c)];  // GLM is m[col][row]
  }
  return checked(v, [&] { return Transform(m); });
}

Transform step(const Value& item) {
  if (!item.isMap() || item.node().size() != 1) {
    item.fail(
        "must be a map with exactly one of translate, scale, rotate, quaternion, matrix "
        "(one step per list item keeps the order explicit), got " +
        (item.isMap() ? std::to_string(item.node().size()) + " keys" : item.describe()));
  }
  Fields f(item, "transform step");
  if (auto v = f.get("translate")) {
    const Vec3 t = v->vec3();
    return checked(*v, [&] { return Transform::translate(t); });
  }
  if (auto v = f.get("scale")) {
    const Vec3 s = v->isScalar() ? Vec3(v->number()) : v->vec3();
    return checked(*v, [&] { return Transform::scale(s); });  // (4.10)
  }
  if (auto v = f.get("rotate")) {
    Fields r(*v, "rotate");
    const Vec3 axis = r.require("axis").vec3();
    const Value angleValue = r.require("angle");
    const double radians = angleValue.number() * kPi / 180.0;  // files use degrees
    r.finish();
    return checked(*v, [&] { return Transform::rotate(axis, radians); });  // (4.22)
  }
  if (auto v = f.get("quaternion")) {
    if (!v->isSequence() || v->node().size() != 4) {
      v->fail(
          "must be 4 numbers [w, x, y, z] (scalar first, as the book writes it in (4.32)), got " +
          v->describe());
    }
    const std::vector<Value> e = v->elements();
    const Quaternion q{e[0].number(), e[1].number(), e[2].number(), e[3].number()};
    return checked(*v, [&] { return Transform::rotate(q); });  // (4.60)
  }
  if (auto v = f.get("matrix")) return matrixStep(*v);
  f.finish();
  return {};
}

}  // namespace

Transform readTransform(const Value& value) {
  if (value.isNull()) return {};
  if (!value.isSequence()) {
    value.fail("must be a list of steps such as [translate: [x, y, z], scale: 2], got " +
               value.describe());
  }
  Transform m;
  for (const Value& item : value.elements()) m = step(item) * m;  // later steps act after
  // Each step was valid; the product can still lose its rank to rounding (scale 1e-200
  // twice), so check it as a whole.
  return checked(value, [&] { return Transform(m.matrix()); });
}

}  // namespace crossray::scene_detail
