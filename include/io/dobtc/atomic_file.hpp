#pragma once
/// \file atomic_file.hpp
/// Output files are written, never replaced:
///  - a regular file, or a path that does not exist yet, is written atomically: the content
///    goes to `<path>.tmp.<pid>` in the same directory, is flushed and fsync'ed, takes the old
///    file's permissions, and is renamed over the target, so a reader (or a crash) never sees
///    a half-written file;
///  - anything else a user may name (a symlink, a FIFO, a device such as /dev/null, a pipe,
///    /dev/stdout, /dev/fd/N) is opened and written through: the link or the special file
///    stays what it was (renaming over /dev/null would replace the device by a regular file).
/// A SIGKILL between the temp file and the rename leaves `<path>.tmp.<pid>`; the next write of the
/// same path removes such files of processes that no longer run.

#include <string>

namespace dobtc {

/// Writes `content` to `path` as above. Creates missing parent directories (for a new path).
/// Throws InputError naming the path ("path: cannot write: <reason>") on failure: the path is
/// the user's input, so a bad one is exit status 2 like any other bad input.
void WriteFileAtomically(const std::string& path, const std::string& content);

/// Writes `text` to `path` as WriteFileAtomically does, or to stdout (flushed) if path is "-";
/// InputError "-: cannot write to stdout" if stdout is closed.
void WriteOutput(const std::string& path, const std::string& text);

/// An output written piece by piece under the same rules (for outputs too large to hold as
/// one string: a Monte Carlo simulate's JSON): a regular or new file is written to
/// `<path>.tmp.<pid>` and renamed over the target by Close(); a link, FIFO or device, or
/// /dev/stdout, /dev/fd/N, or "-" (stdout) is written through. Destroyed without Close() (an
/// exception on the way): the temporary file is removed and the target stays as it was.
/// Throws InputError naming the path, as WriteFileAtomically.
class OutputFile {
 public:
  explicit OutputFile(const std::string& path);
  ~OutputFile();
  OutputFile(const OutputFile&) = delete;
  OutputFile& operator=(const OutputFile&) = delete;
  void Write(const std::string& text);
  void Close();

 private:
  std::string path_, tmp_;
  int fd_ = -1;
  bool owned_ = false;  ///< fd_ was opened here (not stdout or an inherited descriptor)
  unsigned mode_ = 0;   ///< the replaced file's mode, kept
};

/// Checks, before any work is done, that `path` can be written as WriteFileAtomically writes
/// it: not empty, not a directory, not below a regular file, and (unless running as root, who
/// may write anywhere) writable or in a writable directory. Throws InputError naming `what`
/// (the option, e.g. "--json") and the path. "-" (stdout) is always fine.
void CheckOutputPath(const std::string& path, const std::string& what);

/// Removes the regular files `<name>.tmp.<pid>` in `dir` whose process `pid` no longer runs
/// (left by a SIGKILL during a write), only those with <name> == `name_prefix` unless it is
/// empty. Returns how many were removed; never throws.
int RemoveStaleTempFiles(const std::string& dir, const std::string& name_prefix = "");

/// Whether process `pid` is running (kill(pid, 0) does not fail with ESRCH).
bool ProcessAlive(long pid);

}  // namespace dobtc
