#include "geometry/shape_spec.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>

namespace crossray {

namespace {

// A spec's own code asks for a parameter it does not declare: a bug, not an input error.
[[noreturn]] void undeclared(const ShapeSpec& spec, std::string_view name) {
  throw std::logic_error(std::string(spec.name) + " has no parameter '" + std::string(name) + "'");
}

}  // namespace

ShapeArguments::ShapeArguments(const ShapeSpec& spec, std::vector<ParameterValue> values)
    : spec_(spec), values_(std::move(values)) {
  if (values_.size() != spec_.parameters.size()) {
    throw std::logic_error(std::string(spec_.name) + " takes " +
                           std::to_string(spec_.parameters.size()) + " parameters, given " +
                           std::to_string(values_.size()));
  }
}

const ParameterValue& ShapeArguments::value(std::string_view name) const {
  for (std::size_t k = 0; k < spec_.parameters.size(); ++k) {
    if (spec_.parameters[k].name == name) return values_[k];
  }
  undeclared(spec_, name);
}

double ShapeArguments::number(std::string_view name) const { return std::get<double>(value(name)); }
bool ShapeArguments::boolean(std::string_view name) const { return std::get<bool>(value(name)); }
Vec3 ShapeArguments::vector(std::string_view name) const { return std::get<Vec3>(value(name)); }

ShapePtr ShapeSpec::make(const ShapeExample& example) const {
  for (const auto& argument : example.arguments) {
    const auto declared =
        std::find_if(parameters.begin(), parameters.end(),
                     [&](const ShapeParameter& p) { return p.name == argument.first; });
    if (declared == parameters.end()) undeclared(*this, argument.first);
  }
  std::vector<ParameterValue> values;
  for (const ShapeParameter& p : parameters) {
    const auto given = std::find_if(example.arguments.begin(), example.arguments.end(),
                                    [&](const auto& argument) { return argument.first == p.name; });
    if (given != example.arguments.end()) {
      values.push_back(given->second);
    } else if (p.fallback) {
      values.push_back(*p.fallback);
    } else {
      throw std::logic_error(std::string(name) + " example " + std::string(example.name) +
                             " lacks the required parameter '" + std::string(p.name) + "'");
    }
  }
  return build(ShapeArguments(*this, std::move(values)));
}

}  // namespace crossray
