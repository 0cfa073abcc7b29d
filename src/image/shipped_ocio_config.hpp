#pragma once
// ocio/config.ocio, embedded by CMake (crossray_embed_text in src/CMakeLists.txt).
namespace crossray {
extern const char* const kShippedOcioConfig;
}
