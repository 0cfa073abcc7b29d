#pragma once
// Reading whole untrusted files: every file crossray reads (scenes, meshes, glTF assets,
// images, textures) is first checked to be an existing regular file (math/input_files.hpp)
// and its size held against a limit before anything is allocated for it.
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace crossray {

// The bytes of the regular file `path`, at most maxBytes of them. Throws InputError whose
// message starts with `label` (the path, or how a scene names the file): "<label> not found",
// " is a folder, not a file", " is not a regular file ...", " is N bytes, more than the limit
// of M", " cannot be opened", " cannot be read".
std::vector<std::uint8_t> readFileBytes(const std::string& path, const std::string& label,
                                        std::uintmax_t maxBytes);

// The same as text, labelled "<path>: <what>" (what: "mesh file", "scene file", ...).
std::string readFileLimited(const std::string& path, std::uintmax_t maxBytes,
                            std::string_view what);

}  // namespace crossray
