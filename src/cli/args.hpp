#pragma once
// A small command-line parser shared by every subcommand: --name value, --name=value,
// boolean flags, positionals, generated --help text. Errors are UsageError (exit code 1).
#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace crossray::cli {

// Exit codes of every crossray command.
enum ExitCode : int {
  kExitSuccess = 0,
  kExitUsage = 1,     // bad command line
  kExitBadInput = 2,  // bad scene, file or value
  kExitFailure = 3,   // failure while rendering or writing
};

class UsageError : public std::runtime_error {
 public:
  explicit UsageError(const std::string& message) : std::runtime_error(message) {}
};

struct OptionSpec {
  std::string name;       // without the leading dashes
  std::string valueName;  // empty: a boolean flag
  std::string help;
};

class Args {
 public:
  Args(std::string command, std::string usage, std::string description,
       std::vector<OptionSpec> options);

  // Throws UsageError for unknown options or missing values. Returns false if --help was
  // given (the help text has then been printed to stdout).
  bool parse(int argc, char** argv);

  bool has(const std::string& name) const { return values_.count(name) > 0; }
  std::optional<std::string> value(const std::string& name) const;
  // Typed accessors: throw UsageError naming the option and the bad value.
  std::optional<int> intValue(const std::string& name, int lowest, int highest) const;
  std::optional<std::uint64_t> uint64Value(const std::string& name) const;
  const std::vector<std::string>& positionals() const { return positionals_; }

  std::string helpText() const;

 private:
  const OptionSpec* find(const std::string& name) const;
  std::string command_, usage_, description_;
  std::vector<OptionSpec> options_;
  std::map<std::string, std::string> values_;
  std::vector<std::string> positionals_;
};

}  // namespace crossray::cli
