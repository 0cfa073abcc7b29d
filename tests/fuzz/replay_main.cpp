// Replays a fuzz target's regression corpus without libFuzzer (the normal build's CTest
// tests fuzz/replay/<target>): links one tests/fuzz/fuzz_*.cpp and calls its
// LLVMFuzzerTestOneInput on every file given, or found under a folder given, in name order.
// Each input runs in a process of its own under a time limit, so that a crash, an escaping
// exception, a sanitizer report or a hang is one failed input, never a stuck run:
//   <replay> [--timeout SECONDS] FILE_OR_FOLDER...      (default 5 s per input)
// Exits 0 when every input returned normally, 1 when one did not, 2 on bad usage.
// The process for an input is this program executed anew (--one FILE), not a bare fork:
// the libraries' static initializers start threads (a thread pool), and a fork of a
// multi-threaded process can deadlock on a lock one of them held.
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size);

namespace {

namespace fs = std::filesystem;

// --one FILE: reads the input and hands it to the target. The parent's alarm() survives the
// exec; SIGALRM's default action ends the process and the parent reports a timeout.
int runInput(const char* file) {
  std::ifstream in(file, std::ios::binary);
  const std::vector<char> bytes((std::istreambuf_iterator<char>(in)),
                                std::istreambuf_iterator<char>());
  if (!in.eof() && in.fail()) {
    std::fprintf(stderr, "replay: cannot read %s\n", file);
    return 3;
  }
  LLVMFuzzerTestOneInput(reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size());
  return 0;  // returning from main: static destructors and LeakSanitizer's check run
}

// An empty string when the input passed, else what went wrong.
std::string replay(const char* self, const fs::path& file, unsigned timeoutSeconds) {
  std::fflush(nullptr);
  const pid_t child = fork();
  if (child < 0) return std::string("fork failed: ") + std::strerror(errno);
  if (child == 0) {
    // Only async-signal-safe calls between fork and exec.
    alarm(timeoutSeconds);
    const char* const args[] = {self, "--one", file.c_str(), nullptr};
    execv("/proc/self/exe", const_cast<char* const*>(args));
    _exit(127);
  }
  int status = 0;
  while (waitpid(child, &status, 0) < 0) {
    if (errno != EINTR) return std::string("waitpid failed: ") + std::strerror(errno);
  }
  if (WIFEXITED(status)) {
    if (WEXITSTATUS(status) == 0) return "";
    if (WEXITSTATUS(status) == 127) return "could not execute /proc/self/exe";
    return "exited with status " + std::to_string(WEXITSTATUS(status));
  }
  if (WIFSIGNALED(status)) {
    if (WTERMSIG(status) == SIGALRM) {
      return "timed out (no return within " + std::to_string(timeoutSeconds) + " s)";
    }
    return std::string("killed by signal ") + std::to_string(WTERMSIG(status)) + " (" +
           strsignal(WTERMSIG(status)) + ")";
  }
  return "ended with wait status " + std::to_string(status);
}

int usage(const char* program) {
  std::fprintf(stderr, "usage: %s [--timeout SECONDS] FILE_OR_FOLDER...\n", program);
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc == 3 && std::strcmp(argv[1], "--one") == 0) return runInput(argv[2]);
  unsigned timeoutSeconds = 5;
  std::vector<fs::path> inputs;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "--timeout" && i + 1 < argc) {
      const long value = std::strtol(argv[++i], nullptr, 10);
      if (value < 1 || value > 3600) return usage(argv[0]);
      timeoutSeconds = static_cast<unsigned>(value);
    } else if (fs::is_directory(arg)) {
      std::vector<fs::path> found;
      for (const auto& entry : fs::recursive_directory_iterator(arg)) {
        if (entry.is_regular_file()) found.push_back(entry.path());
      }
      std::sort(found.begin(), found.end());
      inputs.insert(inputs.end(), found.begin(), found.end());
    } else if (fs::is_regular_file(arg)) {
      inputs.emplace_back(arg);
    } else {
      std::fprintf(stderr, "replay: %s is neither a file nor a folder\n", arg.c_str());
      return usage(argv[0]);
    }
  }
  if (inputs.empty()) {
    std::fprintf(stderr, "replay: no inputs found\n");
    return usage(argv[0]);
  }

  std::size_t failed = 0;
  for (const fs::path& file : inputs) {
    const std::string problem = replay(argv[0], file, timeoutSeconds);
    if (problem.empty()) {
      std::printf("ok      %s\n", file.c_str());
    } else {
      ++failed;
      std::printf("FAILED  %s: %s\n", file.c_str(), problem.c_str());
    }
  }
  std::printf("replay: %zu passed, %zu failed\n", inputs.size() - failed, failed);
  return failed == 0 ? 0 : 1;
}
