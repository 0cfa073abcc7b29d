#pragma once
// Running the crossray executable from the CLI tests: a fresh scratch folder per test, the
// exit code and both output streams captured.
#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace crossray::cli_test {

namespace fs = std::filesystem;

struct CommandResult {
  int exitCode = -1;
  std::string out, err;
};

// <build>/test-output/<suite>/<name>, emptied.
inline fs::path freshOutputDir(const std::string& suite, const std::string& name) {
  const fs::path dir = fs::path(CROSSRAY_BINARY_DIR) / "test-output" / suite / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

inline std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// Runs `ENVIRONMENT crossray ARGS` in `workingDir` with no standard input; the streams are
// captured through files in `scratch`.
inline CommandResult runCrossray(const std::string& args, const fs::path& scratch,
                                 const fs::path& workingDir, const std::string& environment = "") {
  const fs::path out = scratch / "stdout.txt", err = scratch / "stderr.txt";
  const std::string command = "cd '" + workingDir.string() + "' && " + environment + " '" +
                              CROSSRAY_EXECUTABLE + "' " + args + " >'" + out.string() + "' 2>'" +
                              err.string() + "' </dev/null";
  const int status = std::system(command.c_str());
  CommandResult r;
  r.exitCode = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.out = slurp(out);
  r.err = slurp(err);
  return r;
}

}  // namespace crossray::cli_test
