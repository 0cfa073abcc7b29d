// The Khronos glTF-Validator test files: every valid one loads, every invalid one is refused
// or loads with a warning, and the ones whose errors mean out-of-range data are refused.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "math/errors.hpp"
#include "scene/gltf_loader.hpp"
#include "test_data.hpp"

#include <nlohmann/json.hpp>

namespace crossray {
namespace {

namespace fs = std::filesystem;

const fs::path kCorpus = test_data::path("gltf-validator/test");

// Validator errors that say the data is out of range, missing or malformed: the loader must
// refuse these files rather than read past a buffer or guess.
const std::set<std::string> kMustRefuse = {
    "ACCESSOR_INDEX_OOB",
    "ACCESSOR_TOO_LONG",
    "ACCESSOR_SPARSE_COUNT_OUT_OF_RANGE",
    "ACCESSOR_SPARSE_INDEX_OOB",
    "ACCESSOR_SPARSE_INDICES_NON_INCREASING",
    "ACCESSOR_SMALL_BYTESTRIDE",
    "ACCESSOR_OFFSET_ALIGNMENT",
    "ACCESSOR_TOTAL_OFFSET_ALIGNMENT",
    "ACCESSOR_INDEX_PRIMITIVE_RESTART",
    "BUFFER_VIEW_TOO_LONG",
    "BUFFER_VIEW_TOO_BIG_BYTE_STRIDE",
    "BUFFER_VIEW_INVALID_BYTE_STRIDE",
    "BUFFER_BYTE_LENGTH_MISMATCH",
    "BUFFER_MISSING_GLB_DATA",
    "NODE_LOOP",
    "NODE_PARENT_OVERRIDE",
    "SCENE_NON_ROOT_NODE",
    "UNRESOLVED_REFERENCE",
    "MESH_PRIMITIVE_UNEQUAL_ACCESSOR_COUNT",
    "MESH_PRIMITIVE_ATTRIBUTES_ACCESSOR_INVALID_FORMAT",
    "MESH_PRIMITIVE_INDICES_ACCESSOR_INVALID_FORMAT",
    "MESH_PRIMITIVE_INDICES_ACCESSOR_WITH_BYTESTRIDE",
    "INVALID_JSON",
    "IO_ERROR",
    "GLB_INVALID_MAGIC",
    "GLB_INVALID_VERSION",
    "GLB_LENGTH_TOO_SMALL",
    "GLB_LENGTH_MISMATCH",
    "GLB_CHUNK_TOO_BIG",
    "GLB_CHUNK_LENGTH_UNALIGNED",
    "GLB_UNEXPECTED_END_OF_HEADER",
    "GLB_UNEXPECTED_END_OF_CHUNK_HEADER",
    "GLB_UNEXPECTED_END_OF_CHUNK_DATA",
    "GLB_UNEXPECTED_FIRST_CHUNK",
    "GLB_DUPLICATE_CHUNK",
    "GLB_UNEXPECTED_BIN_CHUNK",
    "GLB_EMPTY_CHUNK",
    "KHR_LIGHTS_PUNCTUAL_LIGHT_SPOT_ANGLES",
    "CAMERA_XMAG_YMAG_ZERO",
    "CAMERA_ZFAR_LEQUAL_ZNEAR",
};

// Valid files that are refused on purpose, with the reason the message must give.
const std::map<std::string, std::string> kRefusedOnPurpose = {
    // glTF 2.0, 3.2: a loader that does not support minVersion must not load the file.
    {"base/data/asset/min_version_valid.gltf", "minVersion '2.1'"},
    // glTF 2.0, 3.12: a required extension the loader does not support must refuse the file.
    {"ext/KHR_mesh_quantization/data/primitive/valid.gltf",
     "requires the extension KHR_mesh_quantization"},
};

// The extensions the loader reads; errors inside any other extension's objects need only a
// warning (the loader says it ignores the extension).
bool insideIgnoredExtension(const std::string& pointer) {
  const std::size_t at = pointer.find("/extensions/");
  if (at == std::string::npos) return false;
  const std::string rest = pointer.substr(at + 12);
  const std::string name = rest.substr(0, rest.find('/'));
  return name != "KHR_lights_punctual" && name != "KHR_texture_transform" &&
         name != "KHR_materials_emissive_strength";
}

struct Report {
  int errors = 0;
  std::vector<std::string> codes;     // of the errors (severity 0)
  std::vector<std::string> pointers;  // where each is
};

Report readReport(const fs::path& file) {
  std::ifstream in(file);
  std::stringstream text;
  text << in.rdbuf();
  const auto json = nlohmann::json::parse(text.str(), nullptr, false);
  EXPECT_FALSE(json.is_discarded()) << file;
  Report r;
  if (json.is_discarded()) return r;
  const auto& issues = json["issues"];
  r.errors = issues["numErrors"].get<int>();
  for (const auto& message : issues["messages"]) {
    if (message["severity"] == 0) {
      r.codes.push_back(message["code"].get<std::string>());
      r.pointers.push_back(message.value("pointer", ""));
    }
  }
  return r;
}

TEST(GltfCorpus, ValidatorTestFiles) {
  CROSSRAY_NEED_TEST_DATA("gltf-validator/test");
  std::vector<fs::path> files;
  for (const auto& entry : fs::recursive_directory_iterator(kCorpus)) {
    const std::string ext = entry.path().extension().string();
    if (entry.is_regular_file() && (ext == ".gltf" || ext == ".glb")) files.push_back(entry.path());
  }
  std::sort(files.begin(), files.end());
  ASSERT_GT(files.size(), 300u) << "the corpus in " << kCorpus << " is incomplete";

  std::map<std::string, int> outcomes;
  std::map<std::string, int> refusedByCode;
  for (const fs::path& file : files) {
    const fs::path reportFile = file.string() + ".report.json";
    ASSERT_TRUE(fs::exists(reportFile)) << reportFile;
    const Report report = readReport(reportFile);
    const std::string name = fs::relative(file, kCorpus).string();
    std::string refusal;
    std::size_t warnings = 0;
    try {
      warnings = loadGltf(file.string()).warnings.size();
    } catch (const InputError& e) { refusal = e.what(); }
    // Every message names the file it is about.
    if (!refusal.empty()) {
      EXPECT_NE(refusal.find(file.filename().string()), std::string::npos) << refusal;
    }
    const bool refused = !refusal.empty();
    if (const auto it = kRefusedOnPurpose.find(name); it != kRefusedOnPurpose.end()) {
      EXPECT_NE(refusal.find(it->second), std::string::npos) << name << ": " << refusal;
      ++outcomes["valid, refused on purpose"];
      continue;
    }
    if (report.errors == 0) {
      EXPECT_FALSE(refused) << name << " is valid but was refused: " << refusal;
      ++outcomes[refused    ? "valid, refused (wrong)"
                 : warnings ? "valid, loaded with warnings"
                            : "valid, loaded"];
      continue;
    }
    std::string mustRefuse;
    for (std::size_t k = 0; k < report.codes.size(); ++k) {
      if (kMustRefuse.count(report.codes[k]) && !insideIgnoredExtension(report.pointers[k])) {
        mustRefuse = report.codes[k];
      }
    }
    if (!mustRefuse.empty()) {
      EXPECT_TRUE(refused) << name << " has " << mustRefuse << " but loaded";
      if (refused) ++refusedByCode[mustRefuse];
    } else {
      EXPECT_TRUE(refused || warnings > 0)
          << name << " has validator errors but loaded without a warning";
    }
    ++outcomes[refused    ? "invalid, refused"
               : warnings ? "invalid, loaded with warnings"
                          : "invalid, loaded silently (wrong)"];
  }
  std::cout << "glTF-Validator corpus: " << files.size() << " files\n";
  for (const auto& [outcome, n] : outcomes) std::cout << "  " << n << " " << outcome << "\n";
  std::cout << "refused as required, by validator code:";
  for (const auto& [code, n] : refusedByCode) std::cout << " " << code << " " << n << ";";
  std::cout << "\n";
}

}  // namespace
}  // namespace crossray
