// Replacing a file so that nobody ever sees it half-written, and the outputs of one command
// appearing together or not at all.
#pragma once
#include <functional>
#include <ostream>
#include <string>
#include <vector>

namespace lever {

// Runs `write` on a binary stream to a temporary file beside `path` (same directory, so the final
// rename is atomic), then renames it onto `path`. On any failure the temporary file is removed and
// `path` keeps its old contents (or stays absent):
//   - open, write and rename errors throw InputError "cannot write '<path>': <reason>";
//   - an exception thrown by `write` itself propagates unchanged.
// "-" writes to standard output; a path naming a device or a pipe (/dev/null) is written directly.
// While an OutputBatch is open the rename waits for its commit().
void write_file_atomically(const std::string& path, const std::function<void(std::ostream&)>& write);

// The outputs of one command: while it lives, write_file_atomically leaves each file in its
// temporary, and commit() renames them all. Destroyed uncommitted (an error, an exception), it
// removes them, so a failed run leaves nothing behind. One at a time.
class OutputBatch {
 public:
  OutputBatch();
  ~OutputBatch();
  OutputBatch(const OutputBatch&) = delete;
  OutputBatch& operator=(const OutputBatch&) = delete;
  void commit();
};

// Throws InputError "<option> '<path>': ..." unless `path` could be written: "-", a writable
// device, or a file (existing or not) in an existing writable directory. Empty paths are skipped.
struct OutputPath {
  std::string option;  // "-o", "--summary-json"
  std::string path;
};
void check_writable(const std::vector<OutputPath>& outputs);

// SIGINT, SIGTERM and SIGHUP remove every temporary file still being written or waiting for a
// commit, then end the process as the signal would have.
void remove_temporaries_on_signal();

}  // namespace lever
