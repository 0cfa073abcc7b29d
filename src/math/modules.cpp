#include "math/modules.hpp"

#include <dlfcn.h>
#include <unistd.h>

#include <filesystem>
#include <map>
#include <mutex>
#include <system_error>

#include "math/errors.hpp"

namespace crossray {
namespace fs = std::filesystem;

std::vector<std::string> moduleFolders() {
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (ec) return {CROSSRAY_BUILD_MODULE_DIR};
  const fs::path folder = exe.parent_path();
  return {folder.string(), (folder.parent_path() / "lib" / "crossray").string(),
          CROSSRAY_BUILD_MODULE_DIR};
}

void* moduleEntry(const std::string& file, const char* entry) {
  static std::mutex mutex;
  static std::map<std::string, void*> opened;  // file -> handle, never closed
  const std::lock_guard<std::mutex> lock(mutex);
  void*& handle = opened[file];
  if (handle == nullptr) {
    std::string tried;
    for (const std::string& folder : moduleFolders()) {
      const std::string path = (fs::path(folder) / file).string();
      std::error_code ec;
      if (!fs::exists(path, ec)) {
        tried += "\n  " + path + ": not found";
        continue;
      }
      // RTLD_LAZY: functions bind on first call, as for the libraries the command loads at
      // start (binding all of OIIO's at once costs more than the call that needs them); the
      // module is linked with --no-undefined. RTLD_LOCAL: its copies of crossray's code stay
      // its own.
      handle = ::dlopen(path.c_str(), RTLD_LAZY | RTLD_LOCAL);
      if (handle != nullptr) break;
      const char* why = ::dlerror();
      tried += "\n  " + path + ": " + (why != nullptr ? why : "cannot be loaded");
    }
    if (handle == nullptr) {
      throw RenderError("the module " + file +
                        " is missing or unusable (reinstall crossray):" + tried);
    }
  }
  ::dlerror();
  void* symbol = ::dlsym(handle, entry);
  if (symbol == nullptr) {
    const char* why = ::dlerror();
    throw RenderError("the module " + file + " has no entry " + entry + ": " +
                      (why != nullptr ? why : "unknown reason"));
  }
  return symbol;
}

void throwForeignModule(const std::string& file) {
  throw RenderError("the module " + file +
                    " was built from other sources than this program (reinstall crossray)");
}

}  // namespace crossray
