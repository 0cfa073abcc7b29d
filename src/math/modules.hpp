#pragma once
// crossray's run-time modules: parts of the program whose libraries cost more to load than a
// render takes (OpenGL on OSMesa with LLVM; OpenImageIO and OpenColorIO with their codecs)
// are shared libraries the command opens only when it needs them, so `crossray trace` to
// EXR, `diff` of EXR files and `--version` never load those libraries.
#include <string>
#include <vector>

namespace crossray {

// The folders a module is looked for in, in order: the running executable's folder (the
// crossray command in the build tree), <that folder>/../lib/crossray (an install tree), and
// the build tree's folder of modules (for the test and benchmark programs built beside it).
std::vector<std::string> moduleFolders();

// Opens the module `file` (e.g. "crossray_raster_module.so") from the first of
// moduleFolders() that holds it, once per process, and returns its symbol `entry`. Throws
// RenderError naming every path tried (and the loader's reason) when the module is missing,
// cannot be loaded, or lacks the entry.
void* moduleEntry(const std::string& file, const char* entry);

// Throws the RenderError for a module whose table is not this build's layout.
[[noreturn]] void throwForeignModule(const std::string& file);

// The function table the module's `entry` returns (a `const Table* ()`), checked to have this
// build's layout: Table::kAbiVersion against the table's abiVersion. Throws as moduleEntry does,
// or through throwForeignModule.
template <class Table>
const Table& moduleTable(const std::string& file, const char* entry) {
  using Entry = const Table* (*)();
  const Table* table = reinterpret_cast<Entry>(moduleEntry(file, entry))();
  if (table == nullptr || table->abiVersion != Table::kAbiVersion) throwForeignModule(file);
  return *table;
}

}  // namespace crossray
