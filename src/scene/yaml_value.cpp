#include "scene/yaml_value.hpp"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <limits>

#include "math/errors.hpp"
#include "math/suggestions.hpp"

namespace crossray::scene_detail {

SourceLocation locate(const FileContext& file, const YAML::Mark& mark) {
  if (mark.is_null() || file.commandLine) return {file.path, 0, 0};
  return {file.path, mark.line + 1, mark.column + 1};  // yaml-cpp counts from 0
}

const FileContext& contextOf(const YAML::Node& node, const FileContext& inherited) {
  if (!inherited.overrides) return inherited;
  for (const OverrideNode& o : *inherited.overrides) {
    if (node.is(o.node)) return *o.file;
  }
  return inherited;
}

void fail(const SourceLocation& where, const std::string& message) {
  throw InputError(where.str() + ": " + message);
}

namespace {

std::string lower(std::string_view s) {
  std::string out(s);
  std::transform(out.begin(), out.end(), out.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return out;
}

std::string shorten(const std::string& s) {
  constexpr std::size_t kShown = 40;
  return s.size() > kShown ? s.substr(0, kShown) + "..." : s;
}

}  // namespace

std::string formatNumber(double value) {
  char buffer[32];
  const auto [end, ec] = std::to_chars(buffer, buffer + sizeof buffer, value);
  return ec == std::errc() ? std::string(buffer, end) : std::string("?");
}

// ---------------------------------------------------------------------------------------

Value::Value(YAML::Node node, std::string name, const YAML::Mark& keyMark, const FileContext& file)
    : node_(std::move(node)),
      base_(std::make_shared<const std::string>(std::move(name))),
      keyMark_(keyMark),
      file_(&file) {
  spend();
}

Value::Value(const Value& parent, const YAML::Node& item, int index)
    : node_(item),
      base_(parent.base_),
      keyMark_(parent.node_.Mark()),
      file_(&contextOf(item, *parent.file_)) {
  if (parent.index_[1] >= 0) {
    base_ = std::make_shared<const std::string>(parent.name());  // deeper: spell it out
  } else {
    index_[0] = parent.index_[0];
  }
  index_[index_[0] < 0 ? 0 : 1] = index;
  spend();
}

void Value::spend() const {
  if (file_->budget && ++file_->budget->values > file_->budget->limit) {
    scene_detail::fail(location(), "the scene reads more than " +
                                       std::to_string(file_->budget->limit) +
                                       " values, too many for the size of its text (an alias "
                                       "counts each time it is used)");
  }
}

std::string Value::name() const {
  std::string out = *base_;
  for (const int i : index_) {
    if (i < 0) continue;
    out += '[';  // appended piecewise: GCC 12 warns falsely (-Wrestrict) on "[" + to_string
    out += std::to_string(i);
    out += ']';
  }
  return out;
}

SourceLocation Value::location() const {
  if (node_.IsNull() || node_.Mark().is_null()) return locate(*file_, keyMark_);
  return locate(*file_, node_.Mark());
}

void Value::fail(const std::string& message) const {
  scene_detail::fail(location(), "'" + name() + "' " + message);
}

std::string Value::describe() const {
  if (node_.IsNull()) return "nothing";
  if (node_.IsSequence()) return "a list";
  if (node_.IsMap()) return "a map";
  if (node_.Tag() == "!") return "the string \"" + shorten(node_.Scalar()) + "\"";
  return "'" + shorten(node_.Scalar()) + "'";
}

std::vector<Value> Value::elements() const {
  std::vector<Value> out;
  if (!node_.IsSequence()) return out;
  out.reserve(node_.size());
  int i = 0;
  for (const YAML::Node& item : node_) out.push_back(Value(*this, item, i++));
  return out;
}

// The scalar text of something that must be a number: plain (unquoted) scalars only, so
// that "1" written in quotes is reported rather than silently taken.
std::string Value::scalarForNumber(const char* expected) const {
  if (!node_.IsScalar() || node_.Tag() == "!") {
    fail(std::string("must be ") + expected + ", got " + describe());
  }
  // An explicit tag other than YAML's own numeric ones ("!!str 5") says "not a number".
  if (const std::string& tag = node_.Tag();
      tag != "?" && tag != "tag:yaml.org,2002:int" && tag != "tag:yaml.org,2002:float") {
    fail(std::string("must be ") + expected + ", got a value tagged " + shorten(tag));
  }
  return node_.Scalar();
}

double Value::number() const {
  const std::string s = scalarForNumber("a number");
  std::string_view text(s);
  if (!text.empty() && text.front() == '+') text.remove_prefix(1);
  double value = 0.0;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
  const bool whole = !text.empty() && end == text.data() + text.size();
  if (whole && ec == std::errc() && std::isfinite(value)) return value;  // the common case
  // from_chars reads nan and inf itself; YAML spells them .nan and .inf.
  const std::string l = lower(text);
  const std::string_view bare = (!l.empty() && l[0] == '-') ? std::string_view(l).substr(1) : l;
  if ((whole && ec == std::errc()) || bare == ".nan" || bare == ".inf") {
    fail("must be a finite number, got " + s);
  }
  if (whole && ec == std::errc::result_out_of_range)
    fail("is out of the range of a double: " + shorten(s));
  fail("must be a number, got " + describe());
}

double Value::positive() const {
  const double v = number();
  if (!(v > 0.0)) fail("must be positive, got " + node_.Scalar());
  return v;
}

double Value::nonNegative() const {
  const double v = number();
  if (!(v >= 0.0)) fail("must not be negative, got " + node_.Scalar());
  return v;
}

double Value::inRange(double lo, double hi) const {
  const double v = number();
  if (!(v >= lo && v <= hi)) {
    fail("must be in [" + formatNumber(lo) + ", " + formatNumber(hi) + "], got " + node_.Scalar());
  }
  return v;
}

long long Value::integer(long long lo, long long hi) const {
  const std::string s = scalarForNumber("an integer");
  std::string_view text(s);
  if (!text.empty() && text.front() == '+') text.remove_prefix(1);
  long long value = 0;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (text.empty() || end != text.data() + text.size() || ec != std::errc()) {
    // Scripts sometimes print integers as 640.0: accept integral values written as decimals.
    const double d = number();
    if (d != std::floor(d)) fail("must be an integer, got " + s);
    if (!(d >= double(lo) && d <= double(hi))) {
      fail("must be an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "], got " +
           s);
    }
    return static_cast<long long>(d);
  }
  if (value < lo || value > hi) {
    fail("must be an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "], got " +
         s);
  }
  return value;
}

std::uint64_t Value::unsignedInteger() const {
  const std::string s = scalarForNumber("a non-negative integer");
  std::uint64_t value = 0;
  const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), value);
  if (s.empty() || end != s.data() + s.size() || ec != std::errc()) {
    fail("must be an integer in [0, 2^64 - 1], got " + describe());
  }
  return value;
}

bool Value::boolean() const {
  if (node_.IsScalar() && node_.Tag() != "!") {
    const std::string& s = node_.Scalar();
    // YAML 1.2 spellings only; yes/no/on/off are YAML 1.1 and read ambiguously.
    if (s == "true" || s == "True" || s == "TRUE") return true;
    if (s == "false" || s == "False" || s == "FALSE") return false;
  }
  fail("must be true or false, got " + describe());
}

std::string Value::string() const {
  if (!node_.IsScalar() || node_.Scalar().empty()) fail("must be a name, got " + describe());
  // A NUL ("\0" in a quoted string) would cut a file name short where the system reads it.
  if (const std::size_t nul = node_.Scalar().find('\0'); nul != std::string::npos) {
    fail("must not contain a NUL character (at character " + std::to_string(nul + 1) + ")");
  }
  return node_.Scalar();
}

Vec3 Value::vec3() const {
  if (!node_.IsSequence() || node_.size() != 3) {
    fail("must be a list of 3 numbers [x, y, z], got " +
         (node_.IsSequence() ? "a list of " + std::to_string(node_.size()) : describe()));
  }
  const std::vector<Value> e = elements();
  return {e[0].number(), e[1].number(), e[2].number()};
}

Vec3 Value::direction() const {
  const Vec3 v = vec3();
  const double len = glm::length(v);
  if (!(len > 0.0) || !std::isfinite(len)) fail("must be a non-zero vector");
  return v / len;
}

Color Value::color(double maxComponent) const {
  Color c;
  if (node_.IsScalar()) {
    c = Color(number());
  } else if (node_.IsSequence() && node_.size() == 3) {
    c = vec3();
  } else {
    fail("must be a colour: a number or [r, g, b], got " +
         (node_.IsSequence() ? "a list of " + std::to_string(node_.size()) : describe()));
  }
  for (int k = 0; k < 3; ++k) {
    if (!(c[k] >= 0.0 && c[k] <= maxComponent)) {
      fail("components must be in [0, " + formatNumber(maxComponent) + "], got " +
           formatNumber(c[k]));
    }
  }
  return c;
}

void Value::failChoice(const std::string& got, const std::vector<std::string>& names) const {
  std::string list;
  for (std::size_t k = 0; k < names.size(); ++k) list += (k ? ", " : "") + names[k];
  fail("must be one of " + list + "; got '" + shorten(got) + "'" + didYouMean(got, names));
}

// ---------------------------------------------------------------------------------------

Fields::Fields(const Value& map, std::string what) : self_(map), what_(std::move(what)) {
  if (map.isNull()) return;
  if (!map.isMap()) map.fail("must be a map of keys (" + what_ + "), got " + map.describe());
  for (auto it = map.node().begin(); it != map.node().end(); ++it) {
    // By value: the iterator hands out a temporary pair.
    const YAML::Node key = it->first;
    const YAML::Node value = it->second;
    const FileContext& file = contextOf(value, map.file());
    const SourceLocation keyAt = locate(file, key.Mark());
    if (!key.IsScalar()) fail(keyAt, "keys in " + what_ + " must be plain names");
    const std::string name = key.Scalar();
    if (const Entry* previous = find(name)) {
      fail(keyAt, "duplicate key '" + name + "' in " + what_ + " (first given at " +
                      locate(map.file(), previous->keyNode.Mark()).str() + ")");
    }
    entries_.push_back({name, key, value, &file, false});
  }
}

const Fields::Entry* Fields::find(std::string_view key) const {
  for (const Entry& e : entries_) {
    if (e.key == key) return &e;
  }
  return nullptr;
}

std::optional<Value> Fields::get(std::string_view key) {
  if (std::find(asked_.begin(), asked_.end(), key) == asked_.end()) asked_.emplace_back(key);
  for (Entry& e : entries_) {
    if (e.key == key) {
      e.used = true;
      return Value(e.value, e.key, e.keyNode.Mark(), *e.file);
    }
  }
  return std::nullopt;
}

Value Fields::require(std::string_view key) {
  if (auto v = get(key)) return *v;
  fail(location(), what_ + " needs the key '" + std::string(key) + "'");
}

bool Fields::has(std::string_view key) const { return find(key) != nullptr; }

SourceLocation Fields::keyLocation(std::string_view key) const {
  const Entry* e = find(key);
  return e ? locate(*e->file, e->keyNode.Mark()) : location();
}

double Fields::number(std::string_view key, double fallback) {
  const auto v = get(key);
  return v ? v->number() : fallback;
}

double Fields::positive(std::string_view key, double fallback) {
  const auto v = get(key);
  return v ? v->positive() : fallback;
}

double Fields::nonNegative(std::string_view key, double fallback) {
  const auto v = get(key);
  return v ? v->nonNegative() : fallback;
}

bool Fields::boolean(std::string_view key, bool fallback) {
  const auto v = get(key);
  return v ? v->boolean() : fallback;
}

Color Fields::color(std::string_view key, const Color& fallback, double maxComponent) {
  const auto v = get(key);
  return v ? v->color(maxComponent) : fallback;
}

void Fields::finish(const std::function<std::string(const std::string&)>& misplaced) {
  for (const Entry& e : entries_) {
    if (e.used) continue;
    const SourceLocation at = locate(*e.file, e.keyNode.Mark());
    const std::string explanation = misplaced ? misplaced(e.key) : std::string();
    if (!explanation.empty()) fail(at, "key '" + e.key + "' " + explanation);
    fail(at, "unknown key '" + shorten(e.key) + "' in " + what_ + didYouMean(e.key, asked_));
  }
}

}  // namespace crossray::scene_detail
