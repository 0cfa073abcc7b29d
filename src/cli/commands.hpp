#pragma once
// The crossray subcommands. Each takes the arguments after its name and returns an exit
// code (cli/args.hpp): 0 success, 1 usage, 2 bad input, 3 failure while rendering/writing.
namespace crossray::cli {

int runTrace(int argc, char** argv);
int runRaster(int argc, char** argv);
// Exit codes as OpenImageIO's idiff: 0 pass, 1 warning, 2 failure, 3 mismatch, 4 file error.
int runDiff(int argc, char** argv);
// crossray check SCENE...: both pipelines in comparison mode, two stages (docs/comparison.md);
// diff's exit codes, 4 also for a scene that cannot be read or is invalid.
int runCheck(int argc, char** argv);
// crossray report ENTRY.json|FOLDER... -o PAGE.html: the regression run's HTML page.
int runReport(int argc, char** argv);
// crossray export SCENE --to FORMAT -o OUT: the scene in another renderer's format.
int runExport(int argc, char** argv);
// crossray merge TILE.exr... -o FULL.exr: crop renders assembled into the full frame.
int runMerge(int argc, char** argv);
// crossray convert IN.exr -o OUT.png|jpg: a render's display image, as trace would write it.
int runConvert(int argc, char** argv);
// crossray farm frame|suite: a frame's crops or a regression suite as a Slurm job array and a
// dependent job that merges the tiles or writes the report (docs/farm.md).
int runFarm(int argc, char** argv);

}  // namespace crossray::cli
