#pragma once
// The temporary files and directories of this process, for the signal handler: files are unlinked
// at once (the process then dies of the signal, as it would have); while a directory is being
// written the first signal only raises a flag that the writer polls, so that it unwinds and removes
// the whole directory (a recursive removal is not async-signal-safe). A second signal kills at once.
#include <string>

namespace lanemap::detail {

/// Registers a temporary file (its "-journal" side file goes with it); false when no slot is free.
bool register_temp_file(const std::string& path);
void unregister_temp_file(const std::string& path);
void register_temp_dir();
void unregister_temp_dir();
bool interrupt_flag();

} // namespace lanemap::detail
