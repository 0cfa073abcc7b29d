#pragma once
// Internal to crossray_scene (the only code that sees yaml-cpp): typed reading of YAML
// values where every failure is an InputError "file:line:column: message" naming the key.
#include <cstdint>
#include <filesystem>
#include <functional>
#include <initializer_list>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "math/types.hpp"
#include "scene/scene.hpp"

namespace crossray::scene_detail {

// Values read in one load, over all files. YAML aliases let a small file name one big node
// many times; bounding the values read by the size of the text keeps such a file from
// expanding into unbounded work and memory. Plain YAML spells at most one value per two
// bytes ("0,"), so the bound allows every value to be used eight times over, plus a base
// for small files that reuse anchors a lot.
inline constexpr std::uint64_t kBaseValueBudget = std::uint64_t(1) << 18;
inline constexpr std::uint64_t kValueBudgetPerByte = 4;

struct LoadBudget {
  std::uint64_t values = 0;
  std::uint64_t limit = kBaseValueBudget;  // raised by kValueBudgetPerByte per byte loaded
};

struct FileContext;

// A value a command-line override put into the scene file's tree, and the context it is
// reported under.
struct OverrideNode {
  YAML::Node node;
  const FileContext* file;
};

// The file a value came from.
struct FileContext {
  std::string path;           // as shown in messages
  std::filesystem::path dir;  // relative paths inside the file start here
  LoadBudget* budget = nullptr;
  // The values overrides put into this file's tree (empty for most files); a value found
  // here is reported under its override's context instead.
  const std::vector<OverrideNode>* overrides = nullptr;
  bool commandLine = false;  // an override: messages name it, with no line or column
};

// A command-line override's value has no place in a file: locations in it are the
// override's text alone.
SourceLocation locate(const FileContext& file, const YAML::Mark& mark);
// The context `node` is reported under: an override's, if an override put it there, else
// `inherited`.
const FileContext& contextOf(const YAML::Node& node, const FileContext& inherited);
[[noreturn]] void fail(const SourceLocation& where, const std::string& message);

// Shortest round-trip text of a number, for messages.
std::string formatNumber(double value);

// A YAML node together with the name it is reported under ("radius", "positions[3]").
// Cheap to copy: inline meshes make one per number.
class Value {
 public:
  // keyMark: where the key naming this value is, reported when the value itself is empty.
  Value(YAML::Node node, std::string name, const YAML::Mark& keyMark, const FileContext& file);

  const YAML::Node& node() const { return node_; }
  std::string name() const;
  const FileContext& file() const { return *file_; }
  // Of the value itself; of its key when the value is empty (an empty value has no text).
  SourceLocation location() const;
  // Throws "location: 'name' message".
  [[noreturn]] void fail(const std::string& message) const;

  bool isNull() const { return node_.IsNull(); }
  bool isScalar() const { return node_.IsScalar(); }
  bool isSequence() const { return node_.IsSequence(); }
  bool isMap() const { return node_.IsMap(); }
  // "a list", "a map", "nothing", "the string 'abc'", "'abc'" (plain scalar).
  std::string describe() const;

  std::vector<Value> elements() const;  // a sequence's items, named name[i]

  double number() const;  // finite
  double positive() const;
  double nonNegative() const;
  double inRange(double lo, double hi) const;  // closed interval
  long long integer(long long lo, long long hi) const;
  std::uint64_t unsignedInteger() const;  // any value that fits in 64 bits
  bool boolean() const;
  std::string string() const;  // a non-empty scalar, plain or quoted
  Vec3 vec3() const;           // [x, y, z]
  Vec3 direction() const;      // a non-zero [x, y, z], normalized
  // A grey level c or [r, g, b]; components in [0, maxComponent].
  Color color(double maxComponent = kMaxRadiance) const;

  template <class E>
  E choice(std::initializer_list<std::pair<std::string_view, E>> options) const {
    const std::string s = string();
    std::vector<std::string> names;
    for (const auto& [text, value] : options) {
      if (s == text) return value;
      names.emplace_back(text);
    }
    failChoice(s, names);
  }

 private:
  [[noreturn]] void failChoice(const std::string& got, const std::vector<std::string>& names) const;
  std::string scalarForNumber(const char* expected) const;

  Value(const Value& parent, const YAML::Node& item, int index);
  void spend() const;  // counts this value against the load's budget

  YAML::Node node_;
  // The name is the key (shared, not copied) and up to two element indices below it.
  std::shared_ptr<const std::string> base_;
  int index_[2] = {-1, -1};
  YAML::Mark keyMark_;
  const FileContext* file_;
};

// The keys of one YAML map, read one by one. finish() rejects every key that nobody asked
// for, suggesting the closest key that was asked for.
class Fields {
 public:
  // `what` names the map in messages ("camera", "sphere object"). An empty value is an empty
  // map; anything else that is not a map is an error.
  Fields(const Value& map, std::string what);

  std::optional<Value> get(std::string_view key);
  Value require(std::string_view key);
  bool has(std::string_view key) const;
  const std::string& what() const { return what_; }
  SourceLocation location() const { return self_.location(); }
  SourceLocation keyLocation(std::string_view key) const;
  const FileContext& file() const { return self_.file(); }

  double number(std::string_view key, double fallback);
  double positive(std::string_view key, double fallback);
  double nonNegative(std::string_view key, double fallback);
  bool boolean(std::string_view key, bool fallback);
  Color color(std::string_view key, const Color& fallback, double maxComponent = kMaxRadiance);

  // `misplaced(key)` may explain a key that belongs elsewhere; "" means simply unknown.
  void finish(const std::function<std::string(const std::string&)>& misplaced = {});

 private:
  struct Entry {
    std::string key;
    YAML::Node keyNode;
    YAML::Node value;
    const FileContext* file;  // the map's, or the override's that put the value there
    bool used = false;
  };
  const Entry* find(std::string_view key) const;

  Value self_;
  std::string what_;
  std::vector<Entry> entries_;
  std::vector<std::string> asked_;
};

}  // namespace crossray::scene_detail
