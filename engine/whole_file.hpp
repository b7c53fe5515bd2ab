// Files that users keep (HTML pages, exported PLY pairs) written whole or not at all: the
// content goes to a temporary file beside the target (`.NAME.tmp-PID-N`, created with
// O_EXCL, so with the usual permissions), is synced and then renamed over the target. A
// failed write (a full disk, a missing folder) removes the temporary file and leaves a file
// already there as it was; a symbolic link at the target is refused, never written through.
#pragma once

#include <string>
#include <string_view>

namespace isopart {

// Throws std::runtime_error starting with `path`: ": exists as a symbolic link; not written
// through", ": cannot open for writing" (with the folder named when it does not exist) or
// ": write failed (REASON)".
void write_whole_file(const std::string& path, std::string_view content);

}  // namespace isopart
