#pragma once
// A checker of pbrt-v4 scene-file syntax for the exporter's tests, written from the format's
// documentation (the pbrt-v4 file format page and its parser): tokens are quoted strings,
// brackets and bare words; `#` starts a comment. Every directive must be known, with its
// arguments; every parameter is a quoted "type name" followed by a bracketed list of values of
// its type and a count its type allows; AttributeBegin/End balance; scene-wide options come
// before WorldBegin and the world after it; a trianglemesh's indices lie inside its P.
// No pbrt-v4 binary is packaged for Debian 12, so this is what the export is checked against.
#include <algorithm>
#include <cstddef>
#include <cstdlib>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace crossray::pbrt_syntax {

struct Parameter {
  std::string type, name;
  std::vector<double> numbers;       // integer, float, point*, vector*, normal, rgb, blackbody
  std::vector<std::string> strings;  // string, texture, bool ("true" / "false")
};

struct Statement {
  std::string directive;        // "Shape", "LookAt", ...
  std::string name;             // the quoted first argument ("sphere"), if any
  std::vector<double> numbers;  // LookAt, Scale, Transform, ... arguments
  std::vector<Parameter> parameters;
  const Parameter* find(const std::string& parameterName) const {
    for (const Parameter& p : parameters) {
      if (p.name == parameterName) return &p;
    }
    return nullptr;
  }
};

struct Parsed {
  std::vector<Statement> statements;
  std::vector<std::string> errors;  // empty: well-formed
  int worldBegins = 0;
};

namespace detail {

struct Token {
  std::string text;  // quoted strings keep their quotes
  int line = 0;
};

inline std::vector<Token> tokenize(const std::string& text, std::vector<std::string>& errors) {
  std::vector<Token> tokens;
  int line = 1;
  for (std::size_t i = 0; i < text.size();) {
    const char c = text[i];
    if (c == '\n') {
      ++line;
      ++i;
    } else if (c == ' ' || c == '\t' || c == '\r') {
      ++i;
    } else if (c == '#') {
      while (i < text.size() && text[i] != '\n') ++i;
    } else if (c == '[' || c == ']') {
      tokens.push_back({std::string(1, c), line});
      ++i;
    } else if (c == '"') {
      std::size_t j = i + 1;
      while (j < text.size() && text[j] != '"' && text[j] != '\n') j += text[j] == '\\' ? 2 : 1;
      if (j >= text.size() || text[j] != '"') {
        errors.push_back("line " + std::to_string(line) + ": unterminated string");
        return tokens;
      }
      tokens.push_back({text.substr(i, j + 1 - i), line});
      i = j + 1;
    } else {
      std::size_t j = i;
      while (j < text.size() && std::string(" \t\r\n\"[]").find(text[j]) == std::string::npos) ++j;
      tokens.push_back({text.substr(i, j - i), line});
      i = j;
    }
  }
  return tokens;
}

inline bool isQuoted(const std::string& t) { return t.size() >= 2 && t.front() == '"'; }

inline std::optional<double> number(const std::string& t, bool integer) {
  if (t.empty() || isQuoted(t)) return std::nullopt;
  char* end = nullptr;
  const double v =
      integer ? double(std::strtol(t.c_str(), &end, 10)) : std::strtod(t.c_str(), &end);
  if (end != t.c_str() + t.size()) return std::nullopt;
  return v;
}

}  // namespace detail

// Directives that take a quoted name then a parameter list, and where they may appear.
enum class Place { Options, World, Anywhere };

inline Parsed parse(const std::string& text) {
  using detail::isQuoted;
  Parsed parsed;
  std::vector<detail::Token> tokens = detail::tokenize(text, parsed.errors);
  const std::map<std::string, Place> named = {{"Camera", Place::Options},
                                              {"Film", Place::Options},
                                              {"Sampler", Place::Options},
                                              {"Integrator", Place::Options},
                                              {"PixelFilter", Place::Options},
                                              {"Accelerator", Place::Options},
                                              {"LightSource", Place::World},
                                              {"AreaLightSource", Place::World},
                                              {"Shape", Place::World},
                                              {"Material", Place::World},
                                              {"MakeNamedMaterial", Place::World}};
  const std::map<std::string, int> fixedNumbers = {
      {"Scale", 3}, {"Translate", 3}, {"Rotate", 4}, {"LookAt", 9}};
  const std::map<std::string, int> counts = {
      {"integer", 1}, {"float", 1},  {"point2", 2},  {"vector2", 2}, {"point3", 3},
      {"vector3", 3}, {"normal", 3}, {"normal3", 3}, {"rgb", 3},     {"blackbody", 1},
      {"bool", 1},    {"string", 1}, {"texture", 1}, {"spectrum", 1}};
  std::vector<std::string> materials;  // MakeNamedMaterial names so far
  auto defined = [&](const std::string& name) {
    return std::find(materials.begin(), materials.end(), name) != materials.end();
  };
  std::size_t i = 0;
  int depth = 0;
  bool world = false;
  auto error = [&](const detail::Token& t, const std::string& what) {
    parsed.errors.push_back("line " + std::to_string(t.line) + ": " + what);
  };
  while (i < tokens.size()) {
    const detail::Token& t = tokens[i++];
    Statement s;
    s.directive = t.text;
    if (t.text == "AttributeBegin") {
      ++depth;
    } else if (t.text == "AttributeEnd") {
      if (--depth < 0) error(t, "AttributeEnd without AttributeBegin");
    } else if (t.text == "WorldBegin") {
      if (world) error(t, "second WorldBegin");
      if (depth != 0) error(t, "WorldBegin inside an attribute block");
      world = true;
      ++parsed.worldBegins;
    } else if (t.text == "ReverseOrientation" || t.text == "Identity") {
    } else if (fixedNumbers.count(t.text)) {
      for (int k = 0; k < fixedNumbers.at(t.text); ++k) {
        const auto v = i < tokens.size() ? detail::number(tokens[i].text, false) : std::nullopt;
        if (!v) {
          error(t, t.text + " needs " + std::to_string(fixedNumbers.at(t.text)) + " numbers");
          break;
        }
        s.numbers.push_back(*v);
        ++i;
      }
    } else if (t.text == "Transform" || t.text == "ConcatTransform") {
      if (i >= tokens.size() || tokens[i].text != "[") {
        error(t, t.text + " needs [");
        break;
      }
      ++i;
      while (i < tokens.size() && tokens[i].text != "]") {
        const auto v = detail::number(tokens[i].text, false);
        if (!v) error(tokens[i], t.text + ": not a number: " + tokens[i].text);
        s.numbers.push_back(v.value_or(0.0));
        ++i;
      }
      if (i >= tokens.size()) error(t, t.text + " without ]");
      ++i;
      if (s.numbers.size() != 16) error(t, t.text + " needs 16 numbers");
    } else if (t.text == "NamedMaterial" || t.text == "ObjectBegin" || t.text == "ObjectInstance" ||
               t.text == "CoordinateSystem" || t.text == "CoordSysTransform" ||
               t.text == "Include" || t.text == "Import") {
      if (i >= tokens.size() || !isQuoted(tokens[i].text)) {
        error(t, t.text + " needs a quoted name");
      } else {
        s.name = tokens[i++].text;
        const std::string bare = s.name.substr(1, s.name.size() - 2);
        if (t.text == "NamedMaterial" && !defined(bare)) {
          error(t, "material " + s.name + " is not defined");
        }
      }
    } else if (named.count(t.text)) {
      const Place place = named.at(t.text);
      if (place == Place::Options && world) error(t, t.text + " after WorldBegin");
      if (place == Place::World && !world) error(t, t.text + " before WorldBegin");
      if (i >= tokens.size() || !isQuoted(tokens[i].text)) {
        error(t, t.text + " needs a quoted name");
        continue;
      }
      s.name = tokens[i].text.substr(1, tokens[i].text.size() - 2);
      ++i;
      // Parameters: "type name" [ values ].
      while (i < tokens.size() && isQuoted(tokens[i].text)) {
        const detail::Token& declaration = tokens[i++];
        const std::string decl = declaration.text.substr(1, declaration.text.size() - 2);
        const std::size_t space = decl.find(' ');
        Parameter p;
        p.type = decl.substr(0, space);
        p.name = space == std::string::npos ? "" : decl.substr(space + 1);
        if (p.name.empty() || p.name.find(' ') != std::string::npos) {
          error(declaration, "parameter " + declaration.text + " is not \"type name\"");
        }
        if (!counts.count(p.type)) error(declaration, "unknown parameter type " + p.type);
        if (i >= tokens.size() || tokens[i].text != "[") {
          error(declaration, "parameter " + declaration.text + " needs a bracketed list");
          continue;
        }
        ++i;
        std::size_t values = 0;
        for (; i < tokens.size() && tokens[i].text != "]"; ++i, ++values) {
          const std::string& v = tokens[i].text;
          if (p.type == "string" || p.type == "texture" || p.type == "spectrum") {
            if (!isQuoted(v)) error(tokens[i], p.name + ": expected a quoted string");
            p.strings.push_back(isQuoted(v) ? v.substr(1, v.size() - 2) : v);
          } else if (p.type == "bool") {
            if (v != "true" && v != "false") error(tokens[i], p.name + ": expected true/false");
            p.strings.push_back(v);
          } else {
            const auto n = detail::number(v, p.type == "integer");
            if (!n) error(tokens[i], p.name + ": expected a number of type " + p.type);
            p.numbers.push_back(n.value_or(0.0));
          }
        }
        if (i >= tokens.size()) {
          error(declaration, "parameter " + declaration.text + " without ]");
          break;
        }
        ++i;
        const std::size_t per = counts.count(p.type) ? std::size_t(counts.at(p.type)) : 1;
        const bool single = p.type == "rgb" || p.type == "bool" || p.type == "blackbody";
        if (values == 0 || values % per != 0 || (single && values != per)) {
          error(declaration,
                "parameter " + declaration.text + " has " + std::to_string(values) + " values");
        }
        s.parameters.push_back(std::move(p));
      }
      if (s.directive == "MakeNamedMaterial") {
        if (const Parameter* parts = s.find("materials")) {
          for (const std::string& part : parts->strings) {
            if (!defined(part)) error(t, "mix part \"" + part + "\" is not defined");
          }
        }
        materials.push_back(s.name);
      }
      if (s.directive == "Shape" && s.name == "trianglemesh") {
        const Parameter* P = s.find("P");
        const Parameter* indices = s.find("indices");
        if (!P || !indices || indices->numbers.size() % 3 != 0) {
          error(t, "trianglemesh needs P and a multiple of 3 indices");
        } else {
          const std::size_t vertices = P->numbers.size() / 3;
          for (double index : indices->numbers) {
            if (index < 0 || index >= double(vertices)) {
              error(t, "trianglemesh index " + std::to_string(index) + " outside its " +
                           std::to_string(vertices) + " P");
              break;
            }
          }
          for (const char* perVertex : {"N", "uv"}) {
            const Parameter* q = s.find(perVertex);
            const std::size_t per = std::string(perVertex) == "N" ? 3 : 2;
            if (q && q->numbers.size() / per != vertices) {
              error(t, std::string("trianglemesh ") + perVertex + " count differs from P");
            }
          }
        }
      }
    } else {
      error(t, "unknown directive " + t.text);
      continue;
    }
    parsed.statements.push_back(std::move(s));
  }
  if (depth != 0) parsed.errors.push_back("unbalanced AttributeBegin/AttributeEnd");
  if (parsed.worldBegins != 1) parsed.errors.push_back("no WorldBegin");
  return parsed;
}

}  // namespace crossray::pbrt_syntax
