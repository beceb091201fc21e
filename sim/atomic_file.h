#pragma once
// Whole files in and out: the one way graspsim writes a result file (to a temporary in the same
// folder, flushed to disk, then renamed over the target, so the target is either the old file or
// the whole new one), and the one way it reads a text input whole.

#include <string>

namespace graspsim::sim {

/// Writes `contents` to `path` atomically (temporary created with O_EXCL beside the target,
/// fsync, rename). On any failure the temporary is removed, the old file is left intact and
/// InputError says "path: cannot write (reason, expected ...)".
void WriteFileAtomically(const std::string& path, const std::string& contents);

/// The whole file at `path` ("-" reads standard input). Throws InputError "path: cannot open
/// the file for reading" when it cannot be opened.
std::string ReadWholeFile(const std::string& path);

}  // namespace graspsim::sim
