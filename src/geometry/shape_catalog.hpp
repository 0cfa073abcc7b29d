#pragma once
// Every analytic shape, as one list of specs (shape_spec.hpp). The scene loader builds shapes
// from it; the tessellation, surface-derivative and accelerator-agreement tests and the
// intersector benchmark run over its examples. Adding a shape is its files under
// geometry/shapes/ (with its spec()) and one line in shapeCatalog() (shapes/shape_catalog.cpp).
#include <string>
#include <string_view>
#include <vector>

#include "geometry/shape_spec.hpp"

namespace crossray {

// In the order the scene format lists the shapes (docs/scene-format.md, and the loader's
// "must be one of" message).
const std::vector<const ShapeSpec*>& shapeCatalog();

// The spec named `name`, or nullptr.
const ShapeSpec* findShapeSpec(std::string_view name);

// Every example of every shape in the catalog, built.
struct CatalogExample {
  const ShapeSpec* spec;
  std::string name;  // the example's name: unique over the catalog
  ShapePtr shape;
};
std::vector<CatalogExample> catalogExamples();

}  // namespace crossray
