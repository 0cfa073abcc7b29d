#pragma once
// A minimal JSON reader for the CLI tests (objects, arrays, strings, numbers,
// true/false/null): it flattens every scalar into path -> text ("overall.maxAbsError",
// "channels.0.channel", "scenes.0.stage1.pass"), and ok() is false on anything that is not
// valid JSON. No JSON library is a dependency of the project, so the tests carry this one.
#include <cctype>
#include <map>
#include <string>

namespace crossray::cli_test {

class Json {
 public:
  explicit Json(const std::string& text) : s_(text) {
    value("");
    skip();
    ok_ = ok_ && i_ == s_.size();
  }
  bool ok() const { return ok_; }
  std::map<std::string, std::string> values;

 private:
  void skip() {
    while (i_ < s_.size() && std::isspace(static_cast<unsigned char>(s_[i_]))) ++i_;
  }
  bool eat(char c) {
    skip();
    if (i_ < s_.size() && s_[i_] == c) return ++i_, true;
    return false;
  }
  std::string string() {
    std::string out;
    if (!eat('"')) return ok_ = false, out;
    while (i_ < s_.size() && s_[i_] != '"') {
      if (static_cast<unsigned char>(s_[i_]) < 0x20) return ok_ = false, out;
      if (s_[i_] == '\\') {
        ++i_;
        if (i_ >= s_.size() || std::string("\"\\/bfnrtu").find(s_[i_]) == std::string::npos) {
          return ok_ = false, out;
        }
        if (s_[i_] == 'u') i_ += 4;
      }
      out += s_[i_++];
    }
    if (i_ >= s_.size()) return ok_ = false, out;
    ++i_;
    return out;
  }
  void value(const std::string& path) {
    skip();
    if (!ok_ || i_ >= s_.size()) return void(ok_ = false);
    const std::string prefix = path.empty() ? "" : path + ".";
    if (eat('{')) {
      if (eat('}')) return;
      do {
        skip();
        const std::string key = string();
        if (!eat(':')) return void(ok_ = false);
        value(prefix + key);
      } while (ok_ && eat(','));
      if (!eat('}')) ok_ = false;
    } else if (eat('[')) {
      if (eat(']')) return;
      int n = 0;
      do value(prefix + std::to_string(n++));
      while (ok_ && eat(','));
      if (!eat(']')) ok_ = false;
    } else if (s_[i_] == '"') {
      values[path] = string();
    } else {
      const std::size_t start = i_;
      while (i_ < s_.size() && std::string("+-.0123456789eEtruefalsn").find(s_[i_]) != std::string::npos) ++i_;
      const std::string word = s_.substr(start, i_ - start);
      char* end = nullptr;
      if (word != "true" && word != "false" && word != "null") {
        std::strtod(word.c_str(), &end);
        if (word.empty() || end != word.c_str() + word.size()) ok_ = false;
      }
      values[path] = word;
    }
  }
  std::string s_;
  std::size_t i_ = 0;
  bool ok_ = true;
};

}  // namespace crossray::cli_test
