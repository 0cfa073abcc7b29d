// crossray convert IN.exr -o OUT.{png,jpg}: a display image of an existing render, through the
// same display transform (image/display.hpp) as trace's and raster's PNG/JPEG output.
#include <algorithm>
#include <cctype>
#include <iostream>
#include <string>
#include <vector>

#include "cli/args.hpp"
#include "cli/commands.hpp"
#include "cli/render_output.hpp"
#include "image/image.hpp"
#include "image/image_io.hpp"
#include "math/errors.hpp"
#include "math/input_files.hpp"

namespace crossray::cli {

namespace {

// The render's provenance (the EXR's crossray:* attributes, less the ones the writer sets for
// the display image itself and names a writer would refuse) and where the pixels came from.
std::vector<Attribute> carriedMetadata(const Image& image, const std::string& input) {
  std::vector<Attribute> metadata;
  const std::string prefix = "crossray:";
  for (const Attribute& a : image.attributes) {
    if (a.name.rfind(prefix, 0) != 0) continue;
    const std::string name = a.name.substr(prefix.size());
    if (name == "colorSpace" || name == "display" || name == "view" || name == "exposure" ||
        name == "convertedFrom" || name.empty() ||
        !std::all_of(name.begin(), name.end(),
                     [](unsigned char c) { return std::isalnum(c) != 0 || c == '_'; })) {
      continue;
    }
    metadata.push_back({name, a.value});
  }
  metadata.push_back({"convertedFrom", input});
  return metadata;
}

}  // namespace

int runConvert(int argc, char** argv) {
  Args args(
      "convert", "crossray convert IN.exr -o OUT.{png,jpg} [options]",
      "Writes the display image of a scene-linear Rec.709 EXR (a trace or raster render): the\n"
      "beauty (R, G, B, and A if present, else opaque) through the same OCIO display/view,\n"
      "exposure and 8-bit quantization as the render commands' PNG/JPEG output, so\n"
      "'trace -o a.exr -o a.png' then 'convert a.exr -o b.png' gives b.png the pixels of a.png\n"
      "(for a float EXR; a --half EXR has rounded the colour). The EXR's crossray:* metadata\n"
      "and camera matrices are carried over, with crossray:convertedFrom = IN. Refused (exit 2,\n"
      "nothing written): a missing or unreadable file, one that is not OpenEXR, one without\n"
      "R, G and B, and OUT naming IN.",
      {
          {"output", "FILE", ".png, .jpg or .jpeg (not the input)"},
          {"display", "NAME", "OCIO display (default: the config's)"},
          {"view", "NAME", "OCIO view (default: the display's)"},
          exposureOption(),
          {"png-alpha", "", "keep the alpha channel in PNG output (default: opaque)"},
          {"quiet", "", "no summary line"},
      });
  if (!args.parse(argc, argv)) return kExitSuccess;
  if (args.positionals().size() != 1) {
    throw UsageError("convert: expected exactly one input image, got " +
                     std::to_string(args.positionals().size()));
  }
  const std::string input = args.positionals()[0];
  const std::string output = outputPaths("convert", args.values("output")).front();
  if (!isDisplayImagePath(output)) {
    throw UsageError("convert: -o " + output +
                     ": convert writes display images (.png, .jpg, .jpeg); an EXR is "
                     "scene-linear already");
  }
  const float exposure = parseExposure("convert", args.value("exposure"));
  if (input == output || sameFile(input, output)) {
    throw InputError("-o " + output + " is the input " + input + ": refusing to overwrite it");
  }

  Image image = readImage(input);
  if (image.storedTypes.empty()) {
    throw InputError(input +
                     ": not an OpenEXR file (convert takes scene-linear EXR renders; PNG and "
                     "JPEG hold display values already)");
  }
  for (const char* name : {"R", "G", "B"}) {
    if (image.findChannel(name) == nullptr) {
      std::string channels;
      for (const ImageChannel& c : image.channels())
        channels += (channels.empty() ? "" : ", ") + c.name;
      throw InputError(input + ": no " + name + " channel (channels: " + channels +
                       "): convert needs the beauty R, G, B");
    }
  }
  if (image.findChannel("A") == nullptr) image.addChannel("A", 1.0f);

  WriteOptions write;
  write.display = args.value("display").value_or("");
  write.view = args.value("view").value_or("");
  write.exposure = exposure;
  write.displayAlpha = args.has("png-alpha");
  write.metadata = carriedMetadata(image, input);
  write.matrices = image.matrices;
  writeImage(output, image, write);
  if (!args.has("quiet")) {
    std::cerr << "crossray convert: " << input << " -> " << output << ": " << image.width() << "x"
              << image.height() << "\n";
  }
  return kExitSuccess;
}

}  // namespace crossray::cli
