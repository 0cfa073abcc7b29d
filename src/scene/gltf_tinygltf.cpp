// tinygltf's implementation, compiled once with the configuration of gltf_tinygltf.hpp. Debian
// installs it header-only in /usr/include (a system header: its own warnings are not ours);
// it includes the system nlohmann/json.hpp.
#define TINYGLTF_IMPLEMENTATION
#include "scene/gltf_tinygltf.hpp"
