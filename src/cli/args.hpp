#pragma once
// A small command-line parser shared by every subcommand: --name value, --name=value,
// boolean flags, positionals, the common other spellings of options (-o, -t, --samples,
// --nthreads, -D), a short option's value attached (-Dkey=value), generated --help text. Errors are
// UsageError (exit code 1).
#include <cstdint>
#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "scene/scene_loader.hpp"

namespace crossray::cli {

// Exit codes of every crossray command.
enum ExitCode : int {
  kExitSuccess = 0,
  kExitUsage = 1,     // bad command line
  kExitBadInput = 2,  // bad scene, file or value
  kExitFailure = 3,   // failure while rendering or writing
};

// The longest film side --width and --height accept (the scene loader's limit too).
constexpr int kMaxFilmSide = kMaxImageSide;

class UsageError : public std::runtime_error {
 public:
  explicit UsageError(const std::string& message) : std::runtime_error(message) {}
};

struct OptionSpec {
  std::string name;       // without the leading dashes
  std::string valueName;  // empty: a boolean flag
  std::string help;
  bool repeatable = false;  // may be given more than once (values() has them in order)
};

struct FilmSize {
  int width = 0, height = 0;
};

// --width and --height as given, each checked in [1, kMaxFilmSide] when read.
struct FilmSizeRequest {
  std::string command;  // for messages
  std::optional<int> width, height;

  // The size asked of a film of sceneWidth x sceneHeight: both as given; one alone keeps the
  // scene's aspect ratio, the other side round(given x scene other / scene given), halves
  // up, at least 1. nullopt without either. Throws UsageError when the side computed is over
  // kMaxFilmSide.
  std::optional<FilmSize> over(int sceneWidth, int sceneHeight) const;
};

class Args {
 public:
  Args(std::string command, std::string usage, std::string description,
       std::vector<OptionSpec> options);
  // The options, then `more` (a group several commands share, such as sceneOptions()).
  Args(std::string command, std::string usage, std::string description,
       std::vector<OptionSpec> options, const std::vector<OptionSpec>& more);

  // Throws UsageError for unknown options (with the closest names as suggestions), missing
  // values and options that are not repeatable given twice. Returns false if --help was
  // given (the help text has then been printed to stdout).
  bool parse(int argc, char** argv);

  // Another spelling of one of this command's options, for this command only (diff takes
  // idiff's single-dash names: -fail, -od, -q). Call before parse(); help lists it.
  void addAlias(std::string spelling, std::string option);

  bool has(const std::string& name) const { return values_.count(name) > 0; }
  // The option's value (the first, for a repeatable option).
  std::optional<std::string> value(const std::string& name) const;
  // Every value of the option, in command-line order.
  std::vector<std::string> values(const std::string& name) const;
  // Typed accessors: throw UsageError naming the option and the bad value.
  std::optional<int> intValue(const std::string& name, int lowest, int highest) const;
  std::optional<std::uint64_t> uint64Value(const std::string& name) const;
  const std::vector<std::string>& positionals() const { return positionals_; }

  // --threads N in [0, 1024]; 0, also without the option, is every hardware thread.
  int threads() const;
  // --width and --height, read before any scene is: a bad value costs no load or render.
  FilmSizeRequest filmSize() const;

  std::string helpText() const;

 private:
  const OptionSpec* find(const std::string& name) const;
  std::string command_, usage_, description_;
  std::vector<OptionSpec> options_;
  std::vector<std::pair<std::string, std::string>> commandAliases_;  // spelling, option
  std::map<std::string, std::vector<std::string>> values_;
  std::map<std::string, std::string> spelling_;  // how each option given was first spelled
  std::vector<std::string> positionals_;
};

}  // namespace crossray::cli
