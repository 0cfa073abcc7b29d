#include "cli/args.hpp"

#include <algorithm>
#include <charconv>
#include <cstdint>
#include <iostream>
#include <sstream>

#include "math/suggestions.hpp"

namespace crossray::cli {

namespace {

// Other spellings of options, accepted by every command that has the option itself: the
// short forms and what users of other renderers type (pbrt's --spp is ours; --samples,
// --nthreads and -t are Mitsuba's, Cycles' and OIIO's).
struct Alias {
  const char* spelling;
  const char* option;
};
constexpr Alias kAliases[] = {
    {"-h", "help"},       {"-o", "output"},          {"-t", "threads"},
    {"--samples", "spp"}, {"--nthreads", "threads"}, {"-D", "define"},
};

bool isLong(const std::string& spelling) { return spelling.compare(0, 2, "--") == 0; }

}  // namespace

Args::Args(std::string command, std::string usage, std::string description,
           std::vector<OptionSpec> options)
    : command_(std::move(command)),
      usage_(std::move(usage)),
      description_(std::move(description)),
      options_(std::move(options)) {
  options_.push_back({"help", "", "print this help and exit"});
}

Args::Args(std::string command, std::string usage, std::string description,
           std::vector<OptionSpec> options, const std::vector<OptionSpec>& more)
    : Args(std::move(command), std::move(usage), std::move(description), [&] {
        options.insert(options.end(), more.begin(), more.end());
        return std::move(options);
      }()) {}

void Args::addAlias(std::string spelling, std::string option) {
  commandAliases_.emplace_back(std::move(spelling), std::move(option));
}

const OptionSpec* Args::find(const std::string& name) const {
  for (const OptionSpec& o : options_) {
    if (o.name == name) return &o;
  }
  return nullptr;
}

bool Args::parse(int argc, char** argv) {
  for (int i = 0; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg.size() < 2 || arg[0] != '-') {
      positionals_.push_back(arg);  // "-" too: a file name by convention
      continue;
    }
    std::string spelled = arg;
    std::optional<std::string> inlineValue;
    if (const auto eq = arg.find('='); isLong(arg) && eq != std::string::npos) {
      inlineValue = arg.substr(eq + 1);
      spelled = arg.substr(0, eq);
    }
    // A short option's value may follow it directly: -Dfilm.width=320, -ofile.exr; a command's
    // own spelling comes first (diff's -od is not -o with the value "d").
    const bool commandSpelling = std::any_of(commandAliases_.begin(), commandAliases_.end(),
                                             [&](const auto& alias) { return alias.first == arg; });
    if (!isLong(arg) && arg.size() > 2 && !commandSpelling) {
      for (const Alias& a : kAliases) {
        const OptionSpec* o = find(a.option);
        if (o && !o->valueName.empty() && !isLong(a.spelling) &&
            arg.compare(0, 2, a.spelling) == 0) {
          inlineValue = arg.substr(2);
          spelled = arg.substr(0, 2);
        }
      }
    }
    const OptionSpec* spec = nullptr;
    for (const Alias& a : kAliases) {
      if (spelled == a.spelling) spec = find(a.option);
    }
    for (const auto& [spelling, option] : commandAliases_) {
      if (spelled == spelling) spec = find(option);
    }
    if (!spec && isLong(spelled)) spec = find(spelled.substr(2));
    if (!spec) {
      std::vector<std::string> names;
      for (const OptionSpec& o : options_) names.push_back(o.name);
      for (const Alias& a : kAliases) {
        if (isLong(a.spelling) && find(a.option)) names.push_back(std::string(a.spelling + 2));
      }
      const std::size_t dashes = spelled.find_first_not_of('-');
      throw UsageError(command_ + ": unknown option '" + spelled + "'" +
                       didYouMean(spelled.substr(std::min(dashes, spelled.size())), names, "--"));
    }
    if (spec->name == "help") {
      std::cout << helpText();
      return false;
    }
    std::string value;
    if (spec->valueName.empty()) {
      if (inlineValue) throw UsageError(command_ + ": option " + spelled + " takes no value");
    } else if (inlineValue) {
      value = *inlineValue;
    } else {
      if (i + 1 >= argc) throw UsageError(command_ + ": option " + spelled + " needs a value");
      value = argv[++i];
    }
    std::vector<std::string>& given = values_[spec->name];
    if (!given.empty() && !spec->repeatable) {
      const std::string& first = spelling_[spec->name];
      throw UsageError(command_ + ": " +
                       (first == spelled ? spelled + " given twice"
                                         : "--" + spec->name + " given twice (as " + first +
                                               " and " + spelled + ")"));
    }
    given.push_back(value);
    spelling_.emplace(spec->name, spelled);
  }
  return true;
}

std::optional<std::string> Args::value(const std::string& name) const {
  const auto it = values_.find(name);
  if (it == values_.end()) return std::nullopt;
  return it->second.front();
}

std::vector<std::string> Args::values(const std::string& name) const {
  const auto it = values_.find(name);
  return it == values_.end() ? std::vector<std::string>{} : it->second;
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

int Args::threads() const { return intValue("threads", 0, 1024).value_or(0); }

FilmSizeRequest Args::filmSize() const {
  return {command_, intValue("width", 1, kMaxFilmSide), intValue("height", 1, kMaxFilmSide)};
}

std::optional<FilmSize> FilmSizeRequest::over(int sceneWidth, int sceneHeight) const {
  if (!width && !height) return std::nullopt;
  if (width && height) return FilmSize{*width, *height};
  // given / along = other / across, rounded to the nearest integer with halves up.
  const bool byWidth = width.has_value();
  const std::int64_t given = byWidth ? *width : *height;
  const std::int64_t along = byWidth ? sceneWidth : sceneHeight;
  const std::int64_t across = byWidth ? sceneHeight : sceneWidth;
  const std::int64_t other = std::max<std::int64_t>(1, (2 * given * across + along) / (2 * along));
  if (other > kMaxFilmSide) {
    throw UsageError(command + ": --" + (byWidth ? "width " : "height ") + std::to_string(given) +
                     " keeps the scene's " + std::to_string(sceneWidth) + "x" +
                     std::to_string(sceneHeight) + " aspect ratio: the " +
                     (byWidth ? "height" : "width") + " would be " + std::to_string(other) +
                     ", more than " + std::to_string(kMaxFilmSide) +
                     " (give both --width and --height)");
  }
  return byWidth ? FilmSize{int(given), int(other)} : FilmSize{int(other), int(given)};
}

std::string Args::helpText() const {
  std::ostringstream out;
  out << "usage: " << usage_ << "\n\n" << description_ << "\n\noptions:\n";
  for (const OptionSpec& o : options_) {
    std::string left = "  ", also;
    for (const Alias& a : kAliases) {
      if (a.option != o.name) continue;
      if (isLong(a.spelling))
        also += std::string(also.empty() ? " (also " : ", ") + a.spelling;
      else
        left += std::string(a.spelling) + ", ";
    }
    for (const auto& [spelling, option] : commandAliases_) {
      if (option == o.name) also += std::string(also.empty() ? " (also " : ", ") + spelling;
    }
    left += "--" + o.name + (o.valueName.empty() ? "" : " " + o.valueName);
    if (left.size() < 28)
      left.resize(28, ' ');
    else
      left += "  ";
    // A description written on several lines keeps its column on each.
    std::string help;
    for (const char c : o.help) {
      help += c;
      if (c == '\n') help.append(left.size(), ' ');
    }
    out << left << help << (also.empty() ? "" : also + ")") << (o.repeatable ? " (repeatable)" : "")
        << "\n";
  }
  return out.str();
}

}  // namespace crossray::cli
