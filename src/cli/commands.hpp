#pragma once
// The crossray subcommands. Each takes the arguments after its name and returns an exit
// code (cli/args.hpp): 0 success, 1 usage, 2 bad input, 3 failure while rendering/writing.
namespace crossray::cli {

int runTrace(int argc, char** argv);
int runRaster(int argc, char** argv);

}  // namespace crossray::cli
