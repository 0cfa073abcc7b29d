#pragma once
namespace crossray {
extern const char* const kVersion;    // project version, from CMakeLists.txt
extern const char* const kGitCommit;  // short commit of the build, "-dirty" if modified
}  // namespace crossray
