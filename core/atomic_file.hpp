// Replacing a file so that nobody ever sees it half-written.
#pragma once
#include <functional>
#include <ostream>
#include <string>

namespace lever {

// Runs `write` on a binary stream to a temporary file beside `path` (same directory, so the final
// rename is atomic), then renames it onto `path`. On any failure the temporary file is removed and
// `path` keeps its old contents (or stays absent):
//   - open, write and rename errors throw InputError "cannot write '<path>': <reason>";
//   - an exception thrown by `write` itself propagates unchanged.
void write_file_atomically(const std::string& path, const std::function<void(std::ostream&)>& write);

}  // namespace lever
