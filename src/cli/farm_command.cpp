// crossray farm frame|suite: a frame split into crops, or a regression suite split into
// renders, as one Slurm job array and a dependent job that assembles the result
// (docs/farm.md). crossray writes the batch scripts and runs sbatch; scheduling, retries
// (--requeue) and the transport of files (the cluster's shared folder) are Slurm's and the
// site's. Every command a task runs is spelled out in its script: nothing is read from the
// submit host at run time.
#include <fcntl.h>
#include <spawn.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "cli/args.hpp"
#include "cli/commands.hpp"
#include "cli/render_output.hpp"
#include "cli/scene_options.hpp"
#include "image/image_io.hpp"
#include "math/errors.hpp"
#include "scene/gltf_loader.hpp"
#include "scene/scene_loader.hpp"

extern char** environ;

namespace crossray::cli {

namespace {

namespace fs = std::filesystem;

// ---- processes --------------------------------------------------------------------------

// `text` as one word of a bash script: single-quoted, each ' written as '\''. Nothing inside
// single quotes is expanded, so any path (spaces, $, `, newlines) reaches the command as is.
std::string shellQuote(const std::string& text) {
  std::string quoted = "'";
  for (const char c : text) {
    if (c == '\'')
      quoted += "'\\''";
    else
      quoted += c;
  }
  return quoted + "'";
}

std::string shellWords(const std::vector<std::string>& words) {
  std::string line;
  for (const std::string& w : words) {
    if (!line.empty()) line += ' ';
    line += shellQuote(w);
  }
  return line;
}

// The absolute path of `name` on PATH, as a shell would find it.
std::optional<std::string> findOnPath(const std::string& name) {
  const char* path = std::getenv("PATH");
  std::stringstream folders(path ? path : "");
  std::string folder;
  while (std::getline(folders, folder, ':')) {
    // An empty entry is the current folder.
    const fs::path candidate = (folder.empty() ? fs::path(".") : fs::path(folder)) / name;
    std::error_code ec;
    if (fs::is_regular_file(candidate, ec) && access(candidate.c_str(), X_OK) == 0)
      return fs::absolute(candidate, ec).string();
  }
  return std::nullopt;
}

std::string slurmCommand(const std::string& name) {
  if (const auto found = findOnPath(name)) return *found;
  throw RenderError(name +
                    " not found on PATH: crossray farm submits through Slurm's client commands "
                    "(on Debian, tools/install-farm installs them; docs/farm.md)");
}

struct ProcessResult {
  int exitCode = -1;   // the exit status, or 128 + the signal that ended it
  std::string output;  // its standard output
};

// Runs argv[0] (an absolute path) with argv, no shell in between; its standard output is
// captured, its standard error goes to ours unless `quietErrors`.
ProcessResult runProcess(const std::vector<std::string>& argv, bool quietErrors = false) {
  int pipeFds[2];
  if (pipe(pipeFds) != 0) throw RenderError(std::string("pipe: ") + std::strerror(errno));
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_adddup2(&actions, pipeFds[1], STDOUT_FILENO);
  posix_spawn_file_actions_addclose(&actions, pipeFds[0]);
  posix_spawn_file_actions_addclose(&actions, pipeFds[1]);
  if (quietErrors)
    posix_spawn_file_actions_addopen(&actions, STDERR_FILENO, "/dev/null", O_WRONLY, 0);
  std::vector<char*> args;
  for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  pid_t pid = 0;
  const int spawned = posix_spawn(&pid, argv[0].c_str(), &actions, nullptr, args.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  close(pipeFds[1]);
  if (spawned != 0) {
    close(pipeFds[0]);
    throw RenderError("cannot run " + argv[0] + ": " + std::strerror(spawned));
  }
  ProcessResult result;
  char buffer[4096];
  for (;;) {
    const ssize_t n = read(pipeFds[0], buffer, sizeof buffer);
    if (n > 0) {
      result.output.append(buffer, std::size_t(n));
    } else if (n == 0 || errno != EINTR) {
      break;
    }
  }
  close(pipeFds[0]);
  int status = 0;
  while (waitpid(pid, &status, 0) < 0 && errno == EINTR) {}
  result.exitCode = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  return result;
}

// ---- Slurm ------------------------------------------------------------------------------

// Submits a batch script; returns the job id sbatch --parsable prints ("ID" or "ID;cluster").
std::string submit(const std::string& sbatch, std::vector<std::string> options,
                   const std::string& script) {
  std::vector<std::string> argv = {sbatch, "--parsable"};
  argv.insert(argv.end(), options.begin(), options.end());
  argv.push_back(script);
  const ProcessResult r = runProcess(argv);
  std::string id = r.output.substr(0, r.output.find_first_of(";\n"));
  if (r.exitCode != 0 || id.empty() || id.find_first_not_of("0123456789") != std::string::npos) {
    throw RenderError("sbatch " + script + " failed (exit " + std::to_string(r.exitCode) +
                      "): its message is above");
  }
  return id;
}

// The value of KEY=value in scontrol's one-line job record.
std::string recordField(const std::string& record, const std::string& key) {
  const std::string token = " " + key + "=";
  const std::size_t at = (" " + record).find(token);
  if (at == std::string::npos) return "";
  const std::size_t start = at + token.size() - 1;
  return record.substr(start, record.find_first_of(" \n", start) - start);
}

bool isFinalState(const std::string& state) {
  // The states a job leaves no more (Slurm's job_state_string); PENDING, RUNNING, COMPLETING,
  // REQUEUED, SUSPENDED ... are on the way.
  for (const char* s : {"COMPLETED", "FAILED", "CANCELLED", "TIMEOUT", "NODE_FAIL", "PREEMPTED",
                        "BOOT_FAIL", "DEADLINE", "OUT_OF_MEMORY"}) {
    if (state == s) return true;
  }
  return false;
}

struct JobEnd {
  std::string state;
  int exitCode = 0, signal = 0;
};

// How job `id` ended: scontrol while the controller keeps its record (MinJobAge), else
// sacct (the accounting database, where there is one). nullopt while it has not ended.
std::optional<JobEnd> jobEnd(const std::string& id) {
  static const std::string scontrol = slurmCommand("scontrol");
  std::string state, exitCode;
  const ProcessResult r = runProcess({scontrol, "show", "job", "-o", id}, true);
  if (r.exitCode == 0) {
    state = recordField(r.output, "JobState");
    exitCode = recordField(r.output, "ExitCode");
  } else if (const auto sacct = findOnPath("sacct")) {
    const ProcessResult a =
        runProcess({*sacct, "-n", "-X", "-P", "-j", id, "-o", "State,ExitCode"}, true);
    const std::string line = a.output.substr(0, a.output.find('\n'));
    if (a.exitCode == 0 && line.find('|') != std::string::npos) {
      state = line.substr(0, line.find_first_of(" |"));  // "CANCELLED by 0|0:0"
      exitCode = line.substr(line.find('|') + 1);
    }
  }
  if (state.empty()) {
    throw RenderError("Slurm no longer knows job " + id +
                      " (scontrol has purged it and sacct has no record): look at its log");
  }
  if (!isFinalState(state)) return std::nullopt;
  JobEnd end{state};
  std::sscanf(exitCode.c_str(), "%d:%d", &end.exitCode, &end.signal);
  return end;
}

// Waits for job `id` to end; returns its exit code (3 when a signal or Slurm ended it).
int waitForJob(const std::string& id, const std::string& what) {
  // Poll often at first (a small frame ends in seconds), then every 2 s.
  auto interval = std::chrono::milliseconds(200);
  for (;;) {
    if (const auto end = jobEnd(id)) {
      std::cout << "crossray farm: " << what << " job " << id << " " << end->state << " (exit code "
                << end->exitCode << ")\n";
      const bool exited = end->state == "COMPLETED" || end->state == "FAILED";
      if (!exited || end->signal != 0 || (end->state == "FAILED" && end->exitCode == 0))
        return kExitFailure;
      return end->exitCode;
    }
    std::this_thread::sleep_for(interval);
    interval = std::min(interval * 3 / 2, std::chrono::milliseconds(2000));
  }
}

// ---- the work folder --------------------------------------------------------------------

// The script's "# Written by:" line: the command that wrote it, each newline in an argument
// shown as \n, so the comment cannot end early.
std::string writtenBy(const std::string& command, int argc, char** argv) {
  std::string line = "# Written by: ";
  for (const char c : commandLine(command, argc, argv)) {
    if (c == '\n')
      line += "\\n";
    else
      line += c;
  }
  return line + "\n";
}

void writeScript(const fs::path& path, const std::string& text) {
  writeFileAtomically(path.string(), std::vector<unsigned char>(text.begin(), text.end()));
  std::error_code ec;
  fs::permissions(path,
                  fs::perms::owner_all | fs::perms::group_read | fs::perms::group_exec |
                      fs::perms::others_read | fs::perms::others_exec,
                  ec);
}

void makeFolder(const fs::path& path) {
  std::error_code ec;
  fs::create_directories(path, ec);
  if (ec || !fs::is_directory(path))
    throw InputError(path.string() + ": cannot create the folder: " + ec.message());
}

void removeStale(const fs::path& path) {
  std::error_code ec;
  fs::remove(path, ec);
  if (ec) throw InputError(path.string() + ": cannot remove the stale file: " + ec.message());
}

// The crossray binary the tasks run: --crossray, else this very executable.
std::string crossrayOnNodes(const Args& args) {
  if (const auto given = args.value("crossray")) return fs::absolute(*given).string();
  std::error_code ec;
  const fs::path self = fs::read_symlink("/proc/self/exe", ec);
  if (ec) throw RenderError("cannot find this executable (/proc/self/exe): " + ec.message());
  return self.string();
}

// The options of both commands: submission and what follows it.
std::vector<OptionSpec> submitOptions() {
  return {
      {"partition", "NAME", "the Slurm partition of every job (default: the cluster's)"},
      {"wait", "",
       "wait for the last job and exit with its status (default: print the job ids and "
       "return)"},
      {"crossray", "PATH",
       "the crossray executable on the nodes (default: this one, by absolute path)"},
      {"sbatch-arg", "ARG",
       "one more sbatch option for every job (as after --), e.g. --sbatch-arg=--time=10", true},
  };
}

// The sbatch options every job gets: --partition, --sbatch-arg and those after "--".
std::vector<std::string> commonSbatchOptions(const Args& args,
                                             const std::vector<std::string>& afterDashes) {
  std::vector<std::string> options;
  if (const auto p = args.value("partition")) options.push_back("--partition=" + *p);
  for (const std::string& a : args.values("sbatch-arg")) options.push_back(a);
  options.insert(options.end(), afterDashes.begin(), afterDashes.end());
  return options;
}

struct Submission {
  std::string arrayId, finalId;
};

// Submits the array (one task per script line) and the job that assembles its results,
// which runs once every task has ended, however it ended (afterany): a task that failed
// for good leaves a gap the final job reports.
Submission submitArrayAndFinal(const std::string& sbatch, const Args& args,
                               const std::vector<std::string>& afterDashes, const fs::path& work,
                               std::size_t tasks, const std::string& name,
                               const std::string& finalName) {
  const std::vector<std::string> common = commonSbatchOptions(args, afterDashes);
  // --chdir makes the log paths relative: sbatch expands % patterns in --output, so a work
  // folder's own name must not be part of one.
  std::vector<std::string> arrayOptions = {
      "--array=0-" + std::to_string(tasks - 1), "--requeue", "--job-name=crossray-" + name,
      "--chdir=" + work.string(), "--output=logs/" + name + "-%a.out"};
  arrayOptions.insert(arrayOptions.end(), common.begin(), common.end());
  Submission s;
  s.arrayId = submit(sbatch, arrayOptions, (work / (name + ".sbatch")).string());
  std::vector<std::string> finalOptions = {
      "--dependency=afterany:" + s.arrayId, "--job-name=crossray-" + finalName,
      "--chdir=" + work.string(), "--output=logs/" + finalName + ".out"};
  finalOptions.insert(finalOptions.end(), common.begin(), common.end());
  s.finalId = submit(sbatch, finalOptions, (work / (finalName + ".sbatch")).string());
  std::cout << "crossray farm: " << name << " array job " << s.arrayId << " (" << tasks
            << " tasks), " << finalName << " job " << s.finalId << "; work folder " << work.string()
            << std::endl;
  return s;
}

// The arguments before "--" (crossray's) and after it (sbatch's).
std::pair<std::vector<char*>, std::vector<std::string>> splitAtDashes(int argc, char** argv) {
  std::vector<char*> ours;
  std::vector<std::string> theirs;
  int i = 0;
  for (; i < argc && std::strcmp(argv[i], "--") != 0; ++i) ours.push_back(argv[i]);
  for (++i; i < argc; ++i) theirs.emplace_back(argv[i]);
  return {ours, theirs};
}

// ---- crossray farm frame ----------------------------------------------------------------

// The trace options a frame passes to every task as given (the crop and the output are
// the farm's; PNG/JPEG options do not apply: the merged frame is EXR).
const std::vector<OptionSpec>& traceOptions() {
  static const std::vector<OptionSpec> options = {
      {"width", "N", "trace --width (the film width)"},
      {"height", "N", "trace --height"},
      {"spp", "N", "trace --spp"},
      {"seed", "N", "trace --seed"},
      {"max-depth", "N", "trace --max-depth"},
      {"shadows", "on|off", "trace --shadows"},
      {"aov", "LIST", "trace --aov"},
      {"half", "", "trace --half"},
      {"compression", "none|zip|piz|dwaa", "trace --compression"},
      {"z-miss", "inf|VALUE", "trace --z-miss"},
      {"note", "TEXT", "trace --note"},
      {"strict", "", "trace --strict"},
      {"threads", "N",
       "trace --threads of each task (default: the CPUs Slurm gives it, "
       "$SLURM_CPUS_PER_TASK, else 1)"},
      {"tile-size", "N", "trace --tile-size"},
  };
  return options;
}

// The trace options and the scene options (-D, the glTF camera), as every task gets them.
std::vector<OptionSpec> passedOptions() {
  std::vector<OptionSpec> options = traceOptions();
  const std::vector<OptionSpec> scene = sceneOptions();
  options.insert(options.end(), scene.begin(), scene.end());
  return options;
}

int runFarmFrame(int argc, char** argv) {
  std::vector<OptionSpec> options = {
      {"output", "FULL.exr",
       "the merged frame; the work folder FULL.exr.farm/ beside it holds the scripts, "
       "tiles/ and logs/ (required)"},
      {"tiles", "N", "the number of crops (horizontal bands), 1 to the film height (required)"},
  };
  const std::vector<OptionSpec> submit = submitOptions();
  options.insert(options.end(), submit.begin(), submit.end());
  const std::vector<OptionSpec> passedToTasks = passedOptions();
  options.insert(options.end(), passedToTasks.begin(), passedToTasks.end());
  Args args(
      "farm frame", "crossray farm frame SCENE -o FULL.exr --tiles N [options] [-- sbatch options]",
      "Renders one frame on a Slurm cluster: N horizontal bands of (nearly) equal height, one\n"
      "task of one job array each ('crossray trace --crop', every trace option below passed\n"
      "to each task as given), each writing its tile atomically into FULL.exr.farm/tiles/,\n"
      "then a job that depends on the array ('afterany') runs 'crossray merge' into FULL.exr:\n"
      "bit for bit the single-machine render. A task that fails for good leaves its tile out\n"
      "and the merge fails (exit 2) naming the missing pixels. Slurm requeues tasks of failed\n"
      "nodes (--requeue). The work folder must be on storage every node shares. docs/farm.md.\n\n"
      "Exit codes: without --wait 0 when both jobs are submitted; with --wait the merge's\n"
      "(0 merged, 2 tiles missing or refused, 3 the merge job failed otherwise).",
      options);
  const auto [ours, sbatchOptions] = splitAtDashes(argc, argv);
  if (!args.parse(int(ours.size()), const_cast<char**>(ours.data()))) return kExitSuccess;
  if (args.positionals().size() != 1) {
    throw UsageError("farm frame: expected exactly one scene file, got " +
                     std::to_string(args.positionals().size()));
  }
  const auto output = args.value("output");
  if (!output) throw UsageError("farm frame: -o FULL.exr is required");
  const fs::path full = fs::absolute(outputPaths("farm frame", {*output}).front());
  if (full.extension() != ".exr" && full.extension() != ".EXR")
    throw UsageError("farm frame: -o " + *output + ": the merged frame is an .exr file");
  const auto tiles = args.intValue("tiles", 1, kMaxFilmSide);
  if (!tiles) throw UsageError("farm frame: --tiles N is required");

  // The checks trace makes of its options, here, so a bad value costs no submission.
  const FilmSizeRequest filmSize = args.filmSize();
  args.intValue("spp", 1, 65536);
  args.uint64Value("seed");
  args.intValue("max-depth", 0, 64);
  args.intValue("tile-size", 1, 4096);
  args.threads();
  parseAovs("farm frame", args.value("aov").value_or("all"));
  if (parseCompression("farm frame", args.value("compression")) == ExrCompression::Dwaa) {
    throw UsageError(
        "farm frame: --compression dwaa is lossy: its tiles would not merge bit for "
        "bit, and crossray merge refuses them");
  }
  parseDepthMiss("farm frame", args.value("z-miss"));
  if (const auto s = args.value("shadows"); s && *s != "on" && *s != "off")
    throw UsageError("farm frame: --shadows must be on or off, got '" + *s + "'");
  const std::string scenePath = fs::absolute(args.positionals()[0]).string();
  // The film size decides the crops; loading the scene also proves the nodes will read it.
  const SceneDesc scene = loadRequestedScene(sceneRequest("farm frame", args, scenePath));
  const FilmSize film = filmSize.over(scene.film.width, scene.film.height)
                            .value_or(FilmSize{scene.film.width, scene.film.height});
  if (*tiles > film.height) {
    throw UsageError("farm frame: --tiles " + std::to_string(*tiles) + " is more than the film's " +
                     std::to_string(film.height) + " rows (each tile is a band of whole rows)");
  }

  const std::string sbatch = slurmCommand("sbatch");  // before anything is written
  const fs::path work = full.string() + ".farm";
  makeFolder(work / "tiles");
  makeFolder(work / "logs");
  const std::string crossray = crossrayOnNodes(args);
  std::vector<std::string> passed;  // the trace options, as given, in spec order
  for (const OptionSpec& o : passedOptions()) {
    if (!args.has(o.name)) continue;
    if (o.valueName.empty()) passed.push_back("--" + o.name);
    for (const std::string& value :
         o.valueName.empty() ? std::vector<std::string>{} : args.values(o.name))
      passed.insert(passed.end(), {"--" + o.name, value});
  }
  const std::string threads = args.has("threads") ? "" : " --threads \"${SLURM_CPUS_PER_TASK:-1}\"";

  const int digits = int(std::to_string(*tiles - 1).size());
  std::vector<fs::path> tileFiles;
  std::string taskLines, tileList;
  for (int i = 0; i < *tiles; ++i) {
    std::string index = std::to_string(i);
    index.insert(0, std::size_t(digits) - index.size(), '0');
    const fs::path tile = work / "tiles" / ("tile-" + index + ".exr");
    removeStale(tile);  // a task that fails must not leave last run's tile in its place
    tileFiles.push_back(tile);
    // Band i: rows [i H / N, (i + 1) H / N).
    const long y0 = long(i) * film.height / *tiles, y1 = long(i + 1) * film.height / *tiles;
    std::vector<std::string> command = {
        crossray,
        "trace",
        scenePath,
        "--crop",
        "0," + std::to_string(y0) + "," + std::to_string(film.width) + "," + std::to_string(y1),
        "--quiet"};
    command.insert(command.end(), passed.begin(), passed.end());
    command.insert(command.end(), {"-o", tile.string()});
    taskLines += "  " + std::to_string(i) + ") exec " + shellWords(command) + threads + " ;;\n";
    tileList += "  " + shellQuote(tile.string()) + " \\\n";
  }

  const std::string written = writtenBy("farm frame", argc, argv);
  writeScript(work / "tiles.sbatch",
              "#!/bin/bash\n"
              "# crossray farm frame: task I of the job array renders tile I of the frame, a band\n"
              "# of rows (crossray trace --crop x0,y0,x1,y1), and writes it atomically.\n" +
                  written +
                  "set -eu\n"
                  "case \"${SLURM_ARRAY_TASK_ID:?not run as a Slurm array task}\" in\n" +
                  taskLines +
                  "  *) echo \"crossray farm: no tile $SLURM_ARRAY_TASK_ID\" >&2; exit 2 ;;\n"
                  "esac\n");
  writeScript(work / "merge.sbatch",
              "#!/bin/bash\n"
              "# crossray farm frame: once every task of the array has ended, the tiles that\n"
              "# exist are merged; crossray merge refuses a frame with missing pixels (exit 2)\n"
              "# and lists them, and the tiles missing are named here.\n" +
                  written +
                  "set -u\n"
                  "tiles=()\n"
                  "for tile in \\\n" +
                  tileList +
                  "  ; do\n"
                  "  if [ -f \"$tile\" ]; then\n"
                  "    tiles+=(\"$tile\")\n"
                  "  else\n"
                  "    task=${tile##*/tile-}\n"
                  "    task=$((10#${task%.exr}))\n"
                  "    echo \"crossray farm: missing tile $tile: task $task failed or was "
                  "cancelled (logs/tiles-$task.out)\" >&2\n"
                  "  fi\n"
                  "done\n"
                  "if [ ${#tiles[@]} -eq 0 ]; then\n"
                  "  echo \"crossray farm: no tile was written\" >&2\n"
                  "  exit 2\n"
                  "fi\n"
                  "exec " +
                  shellWords({crossray, "merge"}) + " \"${tiles[@]}\" -o " +
                  shellQuote(full.string()) + "\n");

  const Submission s =
      submitArrayAndFinal(sbatch, args, sbatchOptions, work, std::size_t(*tiles), "tiles", "merge");
  if (!args.has("wait")) return kExitSuccess;
  return waitForJob(s.finalId, "merge");
}

// ---- crossray farm suite ----------------------------------------------------------------

int runFarmSuite(int argc, char** argv) {
  std::vector<OptionSpec> options = {
      {"out", "DIR",
       "the results: DIR/<scene>/<pipeline>/ as the local regression run's, DIR/report.html, "
       "the scripts and logs/ (required)"},
      {"pipelines", "LIST", "trace,raster (default), trace or raster"},
      {"python", "PATH", "the Python 3 on the nodes (default: python3 on PATH, absolute)"},
  };
  const std::vector<OptionSpec> submit = submitOptions();
  options.insert(options.end(), submit.begin(), submit.end());
  Args args(
      "farm suite", "crossray farm suite SCENE.yaml... --out DIR [options] [-- sbatch options]",
      "Runs regression tests on a Slurm cluster: one task of one job array per scene and\n"
      "pipeline, each running the checkout's tools/regression-test exactly as the local\n"
      "regression run does (the reference settings, the comparison with reference/), then a\n"
      "job that depends on the array ('afterany') runs 'crossray report' into\n"
      "DIR/report.html, the local run's page. The scenes are files in one checkout's scenes/\n"
      "folder, which every node reads at the same path. docs/farm.md.\n\n"
      "Exit codes: without --wait 0 when both jobs are submitted; with --wait the report\n"
      "job's: 0 every test passed, 1 a test failed, 2 a test left no result (its task failed\n"
      "or was cancelled), 3 the report could not be written.",
      options);
  const auto [ours, sbatchOptions] = splitAtDashes(argc, argv);
  if (!args.parse(int(ours.size()), const_cast<char**>(ours.data()))) return kExitSuccess;
  if (args.positionals().empty()) throw UsageError("farm suite: expected scene files");
  const auto outText = args.value("out");
  if (!outText) throw UsageError("farm suite: --out DIR is required");
  std::vector<std::string> pipelines;
  const std::string pipelineText = args.value("pipelines").value_or("trace,raster");
  if (pipelineText == "trace,raster")
    pipelines = {"trace", "raster"};
  else if (pipelineText == "trace" || pipelineText == "raster")
    pipelines = {pipelineText};
  else
    throw UsageError("farm suite: --pipelines must be trace,raster, trace or raster, got '" +
                     pipelineText + "'");

  // The checkout: the folder above every scene's scenes/ folder, with tools/regression-test.
  fs::path root;
  std::vector<std::string> names;
  for (const std::string& given : args.positionals()) {
    const fs::path scene = fs::weakly_canonical(fs::absolute(given));
    const fs::path checkout = scene.parent_path().parent_path();
    std::error_code ec;
    if (!fs::is_regular_file(scene, ec) || scene.extension() != ".yaml" ||
        scene.parent_path().filename() != "scenes" ||
        !fs::is_regular_file(checkout / "tools" / "regression-test", ec)) {
      throw InputError(given +
                       ": not a scene of the regression suite (a scenes/NAME.yaml of a "
                       "crossray checkout, beside its tools/regression-test)");
    }
    if (!root.empty() && checkout != root) {
      throw InputError(given + ": not in the checkout of the other scenes (" + root.string() + ")");
    }
    root = checkout;
    names.push_back(scene.stem().string());
  }
  std::string python;
  if (const auto p = args.value("python")) {
    python = fs::absolute(*p).string();
  } else if (const auto found = findOnPath("python3")) {
    python = *found;
  } else {
    throw InputError(
        "farm suite: python3 not found on PATH (tools/regression-test is Python; "
        "give --python PATH)");
  }

  const std::string sbatch = slurmCommand("sbatch");  // before anything is written
  const fs::path out = fs::absolute(*outText);
  makeFolder(out / "logs");
  const std::string crossray = crossrayOnNodes(args);
  const std::string tool = (root / "tools" / "regression-test").string();
  std::string taskLines, checks;
  std::size_t index = 0;
  for (const std::string& name : names) {
    for (const std::string& pipeline : pipelines) {
      const fs::path folder = out / name / pipeline;
      makeFolder(folder);
      // A task that never runs must not leave last run's verdict in its place.
      removeStale(folder / "report-entry.json");
      removeStale(folder / "exit-status");
      taskLines += "  " + std::to_string(index++) + ") folder=" + shellQuote(folder.string()) +
                   "; set -- " +
                   shellWords({python, tool, "--crossray", crossray, "--scene", name, "--pipeline",
                               pipeline, "--out-dir", folder.string()}) +
                   " ;;\n";
      checks +=
          "check " + shellQuote(name + " / " + pipeline) + " " + shellQuote(folder.string()) + "\n";
    }
  }

  const std::string written = writtenBy("farm suite", argc, argv);
  writeScript(out / "tests.sbatch",
              "#!/bin/bash\n"
              "# crossray farm suite: task I of the job array runs regression test I (one scene,\n"
              "# one pipeline) from the checkout, and records its exit status beside its\n"
              "# report entry (written last, atomically) for the report job.\n" +
                  written +
                  "set -u\n"
                  "case \"${SLURM_ARRAY_TASK_ID:?not run as a Slurm array task}\" in\n" +
                  taskLines +
                  "  *) echo \"crossray farm: no test $SLURM_ARRAY_TASK_ID\" >&2; exit 2 ;;\n"
                  "esac\n"
                  "cd " +
                  shellQuote(root.string()) +
                  "\n"
                  "status=0\n"
                  "\"$@\" || status=$?\n"
                  "printf '%s\\n' \"$status\" > \"$folder/exit-status.tmp\"\n"
                  "mv -f \"$folder/exit-status.tmp\" \"$folder/exit-status\"\n"
                  "exit \"$status\"\n");
  writeScript(out / "report.sbatch",
              "#!/bin/bash\n"
              "# crossray farm suite: once every task of the array has ended, the report entries\n"
              "# they left become the regression run's page; the tests that failed or left no\n"
              "# result are named here and set the exit status (2 missing, 1 failed, 0 passed).\n" +
                  written +
                  "set -u\n"
                  "entries=() missing=() failed=() passed=0\n"
                  "check() {\n"
                  "  if [ ! -f \"$2/exit-status\" ]; then\n"
                  "    missing+=(\"$1\")\n"
                  "  elif [ \"$(cat \"$2/exit-status\")\" != 0 ]; then\n"
                  "    failed+=(\"$1\")\n"
                  "  else\n"
                  "    passed=$((passed + 1))\n"
                  "  fi\n"
                  "  if [ -f \"$2/report-entry.json\" ]; then entries+=(\"$2/report-entry.json\"); "
                  "fi\n"
                  "}\n" +
                  checks +
                  "status=0\n"
                  "if [ ${#entries[@]} -gt 0 ]; then\n"
                  "  " +
                  shellWords({crossray, "report"}) + " \"${entries[@]}\" -o " +
                  shellQuote((out / "report.html").string()) +
                  " || status=3\n"
                  "fi\n"
                  "for t in \"${failed[@]}\"; do echo \"crossray farm: failed: $t\"; done\n"
                  "for t in \"${missing[@]}\"; do\n"
                  "  echo \"crossray farm: no result: $t (its task failed or was cancelled: "
                  "logs/tests-I.out)\"\n"
                  "done\n"
                  "echo \"crossray farm: $passed passed, "
                  "${#failed[@]} failed, ${#missing[@]} without a result\"\n"
                  "if [ \"$status\" -ne 0 ]; then exit \"$status\"; fi\n"
                  "if [ ${#missing[@]} -gt 0 ]; then exit 2; fi\n"
                  "if [ ${#failed[@]} -gt 0 ]; then exit 1; fi\n"
                  "exit 0\n");

  const Submission s =
      submitArrayAndFinal(sbatch, args, sbatchOptions, out, index, "tests", "report");
  if (!args.has("wait")) return kExitSuccess;
  return waitForJob(s.finalId, "report");
}

}  // namespace

int runFarm(int argc, char** argv) {
  const std::string usage =
      "usage: crossray farm frame SCENE -o FULL.exr --tiles N [options] [-- sbatch options]\n"
      "       crossray farm suite SCENE.yaml... --out DIR [options] [-- sbatch options]\n"
      "Renders a frame, or runs regression tests, as a Slurm job array (docs/farm.md).\n"
      "Run 'crossray farm frame --help' or 'crossray farm suite --help' for the options.\n";
  const std::string what = argc > 0 ? argv[0] : "";
  if (what == "frame") return runFarmFrame(argc - 1, argv + 1);
  if (what == "suite") return runFarmSuite(argc - 1, argv + 1);
  if (what == "--help" || what == "-h") {
    std::cout << usage;
    return kExitSuccess;
  }
  throw UsageError("farm: expected frame or suite, got '" + what + "'\n" + usage);
}

}  // namespace crossray::cli
