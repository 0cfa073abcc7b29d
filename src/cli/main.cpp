// crossray: one scene file, two independent pipelines that check each other.
#include <cstring>
#include <exception>
#include <iostream>
#include <string>

#include "accel/embree_isa.hpp"
#include "cli/args.hpp"
#include "cli/commands.hpp"
#include "math/errors.hpp"
#include "math/interrupts.hpp"
#include "math/libm_variant.hpp"
#include "version.hpp"

namespace {

using namespace crossray::cli;

struct Subcommand {
  const char* name;
  const char* summary;
  int (*run)(int argc, char** argv);
};

const Subcommand kSubcommands[] = {
    {"trace", "render a scene with the Whitted ray tracer to EXR/PNG/JPEG", runTrace},
    {"raster", "render a scene's direct lighting through OpenGL 4.5 on OSMesa", runRaster},
    {"diff", "compare two images in linear HDR (idiff's options and exit codes)", runDiff},
    {"check", "render a scene through both pipelines and compare them (diff's exit codes)",
     runCheck},
    {"report", "gather regression-test results into one HTML page", runReport},
    {"export", "write a scene for POV-Ray, Mitsuba 3, pbrt-v4 or glTF viewers", runExport},
    {"merge", "assemble the EXR tiles of trace --crop renders into the full frame", runMerge},
    {"farm", "render a frame's tiles or a regression suite as a Slurm job array", runFarm},
    {"convert", "write the PNG/JPEG display image of an EXR render (as trace would)", runConvert},
};

void printHelp() {
  std::cout << "usage: crossray <command> [options]\n"
               "       crossray --help | --version\n\n"
               "crossray renders one scene file through two independent pipelines.\n\n"
               "commands:\n";
  for (const Subcommand& c : kSubcommands) {
    std::string name = c.name;
    name.resize(10, ' ');
    std::cout << "  " << name << c.summary << "\n";
  }
  std::cout << "\nRun 'crossray <command> --help' for a command's options.\n"
               "Exit codes: 0 success, 1 usage error, 2 bad input, 3 failure while rendering or "
               "writing\n"
               "(diff and check use idiff's codes instead: 0 pass, 1 warning, 2 failure, 3 "
               "mismatch, 4 file "
               "error).\n";
}

}  // namespace

int main(int argc, char** argv) {
  crossray::installInterruptHandlers();
  if (argc < 2) {
    printHelp();
    return kExitUsage;
  }
  const std::string command = argv[1];
  if (command == "--help" || command == "-h" || command == "help") {
    printHelp();
    return kExitSuccess;
  }
  if (command == "--version") {
    std::cout << "crossray " << crossray::kVersion << " (" << crossray::kGitCommit << ")\n";
    // What a render on this machine depends on (docs/references.md, "Machine dependence").
    std::string supported;
    for (const std::string& isa : crossray::supportedEmbreeIsas()) supported += " " + isa;
    try {
      const std::string config = crossray::embreeIsaConfigFromEnvironment();
      std::cout << "embree isa: " << crossray::effectiveEmbreeIsa(config)
                << (config.empty() ? "" : " (CROSSRAY_EMBREE_CONFIG=" + config + ")")
                << "; this CPU runs" << supported << "\n";
    } catch (const crossray::InputError& e) {
      std::cerr << "crossray: error: " << e.what() << "\n";
      return kExitBadInput;
    }
    std::cout << "libm: " << crossray::libmVariant() << "\n";
    return kExitSuccess;
  }
  for (const Subcommand& c : kSubcommands) {
    if (command != c.name) continue;
    try {
      return c.run(argc - 2, argv + 2);
    } catch (const UsageError& e) {
      std::cerr << "crossray " << e.what() << "\nRun 'crossray " << command << " --help'.\n";
      return kExitUsage;
    } catch (const crossray::InputError& e) {
      std::cerr << "crossray " << command << ": error: " << e.what() << "\n";
      return kExitBadInput;
    } catch (const std::bad_alloc&) {
      std::cerr << "crossray " << command << ": error: out of memory\n";
      return kExitFailure;
    } catch (const std::exception& e) {
      std::cerr << "crossray " << command << ": error: " << e.what() << "\n";
      return kExitFailure;
    }
  }
  std::cerr << "crossray: unknown command '" << command << "'\nRun 'crossray --help'.\n";
  return kExitUsage;
}
