#include "math/modules.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "math/errors.hpp"

namespace crossray {
namespace {

namespace fs = std::filesystem;

TEST(Modules, FoldersAreBesideTheExecutableThenItsInstallTree) {
  const std::vector<std::string> folders = moduleFolders();
  ASSERT_EQ(folders.size(), 3u);
  const fs::path exe = fs::read_symlink("/proc/self/exe");
  EXPECT_EQ(folders[0], exe.parent_path().string());
  EXPECT_EQ(folders[1], (exe.parent_path().parent_path() / "lib" / "crossray").string());
}

TEST(Modules, AMissingModuleIsARenderErrorNamingEveryPathTried) {
  try {
    moduleEntry("crossray_no_such_module.so", "entry");
    FAIL() << "no error";
  } catch (const RenderError& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find("the module crossray_no_such_module.so is missing"), std::string::npos)
        << message;
    for (const std::string& folder : moduleFolders()) {
      EXPECT_NE(
          message.find((fs::path(folder) / "crossray_no_such_module.so").string() + ": not found"),
          std::string::npos)
          << message;
    }
  }
}

// The build's raster module (src/raster_module/) stands in for any module here.
TEST(Modules, EntriesAreFoundAndAMissingEntryIsNamed) {
  void* entry = moduleEntry("crossray_raster_module.so", "crossray_raster_module");
  EXPECT_NE(entry, nullptr);
  EXPECT_EQ(moduleEntry("crossray_raster_module.so", "crossray_raster_module"), entry);
  try {
    moduleEntry("crossray_raster_module.so", "no_such_entry");
    FAIL() << "no error";
  } catch (const RenderError& e) {
    EXPECT_NE(std::string(e.what()).find("has no entry no_such_entry"), std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace crossray
