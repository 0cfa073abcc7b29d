#pragma once
// Ctrl-C and kill: crossray stops at once (a render is cancelled within the signal's delivery,
// not at the next tile), removes every temporary file it has open, and exits 128 + the signal
// (130 for SIGINT, 143 for SIGTERM, 129 for SIGHUP). Existing outputs stay as they were: an
// output is only ever replaced by renaming a complete temporary file over it.
namespace crossray {

// Installs the handlers for SIGINT, SIGTERM and SIGHUP (the CLI calls it first thing).
void installInterruptHandlers();

// Registers a temporary file for the handlers to remove; call it before creating the file.
// Returns the slot to release once the file is renamed or removed, or -1 when every slot is
// taken (the file is then not removed on a signal).
int registerTemporaryFile(const char* path);
void releaseTemporaryFile(int slot);

}  // namespace crossray
