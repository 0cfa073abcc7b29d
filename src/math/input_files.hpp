#pragma once
// The first check on every file a user names (a scene, a mesh, a texture, an image to compare,
// a report entry): it must be an existing regular file. A FIFO or a device would block a read
// or stream forever, and a folder is not a file.
#include <string>

namespace crossray {

// Throws InputError "<label> not found" / " is a folder, not a file" / " is not a regular
// file (a FIFO, ...)". `label` names the file in messages (its path, or "path: mesh file").
void requireRegularFile(const std::string& path, const std::string& label);

// Whether two paths name the same existing file (the same device and inode, however spelled:
// links, "./", another route through the folders). False when either does not exist.
bool sameFile(const std::string& a, const std::string& b);

}  // namespace crossray
