#include "cli/args.hpp"

#include <charconv>
#include <cstdint>
#include <iostream>
#include <sstream>

namespace crossray::cli {

Args::Args(std::string command, std::string usage, std::string description,
           std::vector<OptionSpec> options)
    : command_(std::move(command)),
      usage_(std::move(usage)),
      description_(std::move(description)),
      options_(std::move(options)) {
  options_.push_back({"help", "", "print this help and exit"});
}

const OptionSpec* Args::find(const std::string& name) const {
  for (const OptionSpec& o : options_) {
    if (o.name == name) return &o;
  }
  return nullptr;
}

bool Args::parse(int argc, char** argv) {
  for (int i = 0; i < argc; ++i) {
    std::string arg = argv[i];
    if (arg == "-h") arg = "--help";
    if (arg == "-o") arg = "--output";
    if (arg.size() > 2 && arg.compare(0, 2, "--") == 0) {
      std::string name = arg.substr(2);
      std::optional<std::string> inlineValue;
      if (const auto eq = name.find('='); eq != std::string::npos) {
        inlineValue = name.substr(eq + 1);
        name = name.substr(0, eq);
      }
      const OptionSpec* spec = find(name);
      if (!spec) throw UsageError(command_ + ": unknown option --" + name);
      if (name == "help") {
        std::cout << helpText();
        return false;
      }
      if (spec->valueName.empty()) {
        if (inlineValue) throw UsageError(command_ + ": option --" + name + " takes no value");
        values_[name] = "";
      } else if (inlineValue) {
        values_[name] = *inlineValue;
      } else {
        if (i + 1 >= argc) throw UsageError(command_ + ": option --" + name + " needs a value");
        values_[name] = argv[++i];
      }
    } else if (arg.size() > 1 && arg[0] == '-') {
      throw UsageError(command_ + ": unknown option " + arg);
    } else {
      positionals_.push_back(arg);
    }
  }
  return true;
}

std::optional<std::string> Args::value(const std::string& name) const {
  const auto it = values_.find(name);
  if (it == values_.end()) return std::nullopt;
  return it->second;
}

std::optional<int> Args::intValue(const std::string& name, int lowest, int highest) const {
  const auto text = value(name);
  if (!text) return std::nullopt;
  int v = 0;
  const auto [end, ec] = std::from_chars(text->data(), text->data() + text->size(), v);
  if (ec != std::errc() || end != text->data() + text->size() || v < lowest || v > highest) {
    throw UsageError(command_ + ": --" + name + " must be an integer in [" +
                     std::to_string(lowest) + ", " + std::to_string(highest) + "], got '" + *text +
                     "'");
  }
  return v;
}

std::optional<std::uint64_t> Args::uint64Value(const std::string& name) const {
  const auto text = value(name);
  if (!text) return std::nullopt;
  std::uint64_t v = 0;
  const auto [end, ec] = std::from_chars(text->data(), text->data() + text->size(), v);
  if (ec != std::errc() || end != text->data() + text->size()) {
    throw UsageError(command_ + ": --" + name + " must be a non-negative integer, got '" + *text +
                     "'");
  }
  return v;
}

std::string Args::helpText() const {
  std::ostringstream out;
  out << "usage: " << usage_ << "\n\n" << description_ << "\n\noptions:\n";
  for (const OptionSpec& o : options_) {
    std::string left = "  --" + o.name + (o.valueName.empty() ? "" : " " + o.valueName);
    if (left.size() < 28)
      left.resize(28, ' ');
    else
      left += "  ";
    out << left << o.help << "\n";
  }
  return out.str();
}

}  // namespace crossray::cli
