// crossray merge TILE.exr... -o FULL.exr: crop renders assembled into the full frame
// (image/tile_merge.hpp; docs/farm.md, "Merging tiles").
#include <filesystem>
#include <iostream>
#include <string>
#include <vector>

#include "cli/args.hpp"
#include "cli/commands.hpp"
#include "cli/render_output.hpp"
#include "image/image_io.hpp"
#include "image/tile_merge.hpp"
#include "math/errors.hpp"
#include "math/input_files.hpp"

namespace crossray::cli {

int runMerge(int argc, char** argv) {
  Args args(
      "merge", "crossray merge TILE.exr... -o FULL.exr [options]",
      "Assembles the EXR tiles of 'crossray trace --crop' renders of one frame into the full\n"
      "frame: every channel, the tiles' compression and their metadata, bit for bit what\n"
      "'crossray trace' of the whole frame writes with the same settings and build, except\n"
      "crossray:commandLine (this command's), crossray:renderTime (the tiles' sum) and\n"
      "DateTime (the latest tile's); crossray:nonFiniteSamples is the tiles' sum, as a full\n"
      "render counts it. Refused (exit 2, nothing written): tiles that overlap or leave\n"
      "pixels uncovered (the missing rectangles are listed as x0,y0,x1,y1), tiles whose\n"
      "scene, inputs, settings, build, channels or compression differ, files that are not\n"
      "crossray EXR renders, lossy (dwaa) tiles, NaN values. Tiles are read one at a time;\n"
      "the output is written atomically (docs/farm.md, \"Merging tiles\").",
      {
          {"output", "FILE.exr", "the merged frame (not one of the tiles)"},
          {"quiet", "", "no summary line"},
      });
  if (!args.parse(argc, argv)) return kExitSuccess;
  const std::vector<std::string>& tiles = args.positionals();
  if (tiles.empty()) throw UsageError("merge: expected one or more tile files");
  // validateOutputPath's checks, before any tile is read.
  const std::string output = outputPaths("merge", args.values("output")).front();
  const std::filesystem::path extension = std::filesystem::path(output).extension();
  if (extension != ".exr" && extension != ".EXR") {
    throw UsageError("merge: -o " + output + ": the merged frame is an .exr file");
  }
  for (const std::string& tile : tiles) {
    if (tile == output || sameFile(tile, output)) {
      throw InputError("-o " + output + " is the tile " + tile +
                       ": refusing to overwrite an input");
    }
  }
  const MergedExr merged = mergeTiles(tiles, commandLine("merge", argc, argv));
  std::vector<unsigned char> bytes;
  try {
    bytes = encodeMergedExr(merged);
  } catch (const std::exception& e) {
    throw RenderError(output + ": cannot write the image: " + e.what());
  }
  writeFileAtomically(output, bytes);
  if (!args.has("quiet")) {
    std::cerr << "crossray merge: " << merged.tiles << " tiles -> " << output << ": "
              << merged.image.width() << "x" << merged.image.height() << ", "
              << merged.image.channels().size() << " channels\n";
  }
  return kExitSuccess;
}

}  // namespace crossray::cli
