#pragma once
// What the scene format needs to know about a shape, declared by the shape itself beside its
// maths (Sphere::spec() in sphere.cpp): its name, its parameters with their kinds and
// defaults, how it is built from them, and the example instances the catalog-driven tests
// and benchmarks use. shape_catalog.hpp lists every shape's spec.
#include <optional>
#include <string_view>
#include <utility>
#include <variant>
#include <vector>

#include "geometry/shape.hpp"

namespace crossray {

// What a parameter holds, which decides how the scene loader reads and checks it (and the
// message a bad value gets, at the value's own location).
enum class ParameterKind {
  PositiveNumber,  // a finite number > 0
  Boolean,         // true or false
  PositiveVector,  // [x, y, z], every component a finite number > 0
  Point,           // [x, y, z] of finite numbers
};

// A number for PositiveNumber, a bool for Boolean, a Vec3 for the two vector kinds.
using ParameterValue = std::variant<double, bool, Vec3>;

struct ShapeParameter {
  std::string_view name;  // the scene-file key
  ParameterKind kind;
  std::optional<ParameterValue> fallback;  // the default; none: the key is required
};

struct ShapeSpec;

// The value of every parameter of one spec, in the spec's order, looked up by name.
class ShapeArguments {
 public:
  ShapeArguments(const ShapeSpec& spec, std::vector<ParameterValue> values);

  double number(std::string_view name) const;
  bool boolean(std::string_view name) const;
  Vec3 vector(std::string_view name) const;

 private:
  const ParameterValue& value(std::string_view name) const;

  const ShapeSpec& spec_;
  std::vector<ParameterValue> values_;
};

// A named instance for tests and benchmarks: the arguments it gives, the rest default.
struct ShapeExample {
  std::string_view name;  // in test and benchmark names: "CappedCylinder"
  std::vector<std::pair<std::string_view, ParameterValue>> arguments;
};

struct ShapeSpec {
  std::string_view name;  // the scene file's `shape:` value, and Shape::typeName()
  // In the order the scene loader reads them (which orders its error messages).
  std::vector<ShapeParameter> parameters;
  // The shape's constructor, which throws InputError naming a bad parameter.
  ShapePtr (*build)(const ShapeArguments& arguments);
  // At least one; the first is the shape's reference instance (the intersector benchmark's).
  std::vector<ShapeExample> examples;

  // Builds `example`: its arguments, the defaults for the other parameters.
  ShapePtr make(const ShapeExample& example) const;
};

}  // namespace crossray
