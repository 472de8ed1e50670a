#include "dobtc/atomic_file.hpp"

#include <dirent.h>
#include <fcntl.h>
#include <signal.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <optional>
#include <system_error>

#include "dobtc/errors.hpp"

namespace dobtc {
namespace {

namespace fs = std::filesystem;

[[noreturn]] void Fail(const std::string& path, const std::string& what, int err = 0) {
  throw InputError(path.empty() ? std::string("(empty path)") : path, 0, "",
                   err ? what + ": " + std::strerror(err) : what);
}

/// The descriptor a path names without opening anything: /dev/stdout, /dev/stderr, /dev/fd/N,
/// /proc/self/fd/N. Written directly, so that a redirected stdout keeps its offset (reopening
/// /dev/stdout with O_TRUNC would overwrite what the process already printed).
std::optional<int> InheritedDescriptor(const std::string& path) {
  if (path == "/dev/stdout") return 1;
  if (path == "/dev/stderr") return 2;
  for (const char* prefix : {"/dev/fd/", "/proc/self/fd/"}) {
    const std::string p(prefix);
    if (path.size() > p.size() && path.compare(0, p.size(), p) == 0) {
      const std::string n = path.substr(p.size());
      if (n.find_first_not_of("0123456789") != std::string::npos || n.size() > 6) return {};
      return std::atoi(n.c_str());
    }
  }
  return {};
}

void WriteAll(int fd, const std::string& content, const std::string& path) {
  std::size_t done = 0;
  while (done < content.size()) {
    const ssize_t n = ::write(fd, content.data() + done, content.size() - done);
    if (n < 0) {
      if (errno == EINTR) continue;
      Fail(path, "cannot write", errno);
    }
    done += static_cast<std::size_t>(n);
  }
}

/// Opens and writes through an existing non-regular path (link, FIFO, device).
/// Opens what `path` names (a link, a FIFO, a device) for writing through it: a regular file
/// at the end of a link is truncated, a dangling link creates its target.
int OpenThrough(const std::string& path) {
  struct stat target {};
  int flags = O_WRONLY | O_NOCTTY | O_CLOEXEC;
  if (::stat(path.c_str(), &target) == 0) {
    if (S_ISDIR(target.st_mode)) Fail(path, "cannot write: it is (a link to) a directory");
    if (S_ISREG(target.st_mode)) flags |= O_TRUNC;  // a link to a regular file
  } else {
    flags |= O_CREAT | O_TRUNC;  // a dangling link: writing creates its target
  }
  const int fd = ::open(path.c_str(), flags, 0666);
  if (fd < 0) Fail(path, "cannot open for writing", errno);
  return fd;
}

/// Creates path's temporary sibling path.tmp.<pid> (its directory made if missing, stale
/// temporaries of dead writers removed) and returns its descriptor; *tmp receives its name.
int CreateTemp(const std::string& path, std::string* tmp) {
  const fs::path target(path);
  const fs::path dir = target.has_parent_path() ? target.parent_path() : fs::path(".");
  if (target.has_parent_path()) {
    std::error_code ec;
    fs::create_directories(dir, ec);
    if (ec) Fail(path, "cannot create directory " + dir.string() + ": " + ec.message());
  }
  RemoveStaleTempFiles(dir.string(), target.filename().string());
  *tmp = path + ".tmp." + std::to_string(::getpid());
  ::unlink(tmp->c_str());  // a leftover of this very pid (a failed earlier write)
  const int fd = ::open(tmp->c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
  if (fd < 0) Fail(path, "cannot create " + *tmp, errno);
  return fd;
}

void WriteThrough(const std::string& path, const std::string& content) {
  const int fd = OpenThrough(path);
  try {
    WriteAll(fd, content, path);
  } catch (...) {
    ::close(fd);
    throw;
  }
  if (::close(fd) != 0 && errno != EINTR) Fail(path, "cannot write", errno);
}

void WriteAtomically(const std::string& path, const std::optional<mode_t>& old_mode,
                     const std::string& content) {
  std::string tmp;
  const int fd = CreateTemp(path, &tmp);
  int err = 0;
  try {
    WriteAll(fd, content, path);
  } catch (...) {
    ::close(fd);
    ::unlink(tmp.c_str());
    throw;
  }
  if (old_mode && ::fchmod(fd, *old_mode & 07777) != 0) err = errno;
  if (!err && ::fsync(fd) != 0) err = errno;
  if (::close(fd) != 0 && !err) err = errno;
  if (!err && ::rename(tmp.c_str(), path.c_str()) != 0) err = errno;
  if (err) {
    ::unlink(tmp.c_str());
    Fail(path, "cannot write", err);
  }
  // The rename itself is durable once the directory is synced (best effort).
  const fs::path target(path);
  const fs::path dir = target.has_parent_path() ? target.parent_path() : fs::path(".");
  const int dfd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (dfd >= 0) {
    ::fsync(dfd);
    ::close(dfd);
  }
}

}  // namespace

bool ProcessAlive(long pid) {
  if (pid <= 0) return false;
  return ::kill(static_cast<pid_t>(pid), 0) == 0 || errno == EPERM;
}

int RemoveStaleTempFiles(const std::string& dir, const std::string& name_prefix) {
  DIR* d = ::opendir(dir.empty() ? "." : dir.c_str());
  if (!d) return 0;
  int removed = 0;
  while (const dirent* e = ::readdir(d)) {
    const std::string name = e->d_name;
    const std::size_t at = name.rfind(".tmp.");
    if (at == std::string::npos || at == 0) continue;
    if (!name_prefix.empty() && name.compare(0, at, name_prefix) != 0) continue;
    const std::string pid = name.substr(at + 5);
    if (pid.empty() || pid.size() > 10 || pid.find_first_not_of("0123456789") != std::string::npos)
      continue;
    if (ProcessAlive(std::atol(pid.c_str()))) continue;
    const std::string full = (fs::path(dir.empty() ? "." : dir) / name).string();
    struct stat st {};
    if (::lstat(full.c_str(), &st) == 0 && S_ISREG(st.st_mode) && ::unlink(full.c_str()) == 0)
      ++removed;
  }
  ::closedir(d);
  return removed;
}

void WriteFileAtomically(const std::string& path, const std::string& content) {
  if (path.empty()) Fail(path, "no output file given");
  if (const std::optional<int> fd = InheritedDescriptor(path)) {
    if (*fd == 1) std::cout.flush();
    if (*fd == 2) std::cerr.flush();
    WriteAll(*fd, content, path);
    return;
  }
  struct stat st {};
  if (::lstat(path.c_str(), &st) != 0) {
    if (errno != ENOENT) Fail(path, "cannot write", errno);  // ENOTDIR: below a file
    WriteAtomically(path, std::nullopt, content);
  } else if (S_ISREG(st.st_mode)) {
    WriteAtomically(path, st.st_mode, content);
  } else if (S_ISDIR(st.st_mode)) {
    Fail(path, "cannot write: it is a directory");
  } else {
    WriteThrough(path, content);
  }
}

void WriteOutput(const std::string& path, const std::string& text) {
  if (path == "-") {
    std::cout << text;
    std::cout.flush();
    if (!std::cout) throw InputError("-", 0, "", "cannot write to stdout");
  } else {
    WriteFileAtomically(path, text);
  }
}

OutputFile::OutputFile(const std::string& path) : path_(path) {
  if (path.empty()) Fail(path, "no output file given");
  if (path == "-") {
    std::cout.flush();
    fd_ = 1;
    return;
  }
  if (const std::optional<int> fd = InheritedDescriptor(path)) {
    if (*fd == 1) std::cout.flush();
    if (*fd == 2) std::cerr.flush();
    fd_ = *fd;
    return;
  }
  struct stat st {};
  const bool exists = ::lstat(path.c_str(), &st) == 0;
  if (!exists && errno != ENOENT) Fail(path, "cannot write", errno);
  if (exists && S_ISDIR(st.st_mode)) Fail(path, "cannot write: it is a directory");
  if (exists && !S_ISREG(st.st_mode)) {  // a link, a FIFO, a device: written through
    fd_ = OpenThrough(path);
    owned_ = true;
    return;
  }
  fd_ = CreateTemp(path, &tmp_);
  owned_ = true;
  if (exists) mode_ = st.st_mode;
}

OutputFile::~OutputFile() {
  if (owned_ && fd_ >= 0) ::close(fd_);
  if (!tmp_.empty()) ::unlink(tmp_.c_str());  // not closed: nothing replaces the target
}

void OutputFile::Write(const std::string& text) {
  if (fd_ < 0) Fail(path_, "cannot write: already closed");
  WriteAll(fd_, text, path_);
}

void OutputFile::Close() {
  if (fd_ < 0) return;
  int err = 0;
  if (!tmp_.empty()) {
    if (mode_ != 0 && ::fchmod(fd_, mode_ & 07777) != 0) err = errno;
    if (!err && ::fsync(fd_) != 0) err = errno;
  }
  if (owned_ && ::close(fd_) != 0 && !err && errno != EINTR) err = errno;
  fd_ = -1;
  if (!tmp_.empty()) {
    if (!err && ::rename(tmp_.c_str(), path_.c_str()) != 0) err = errno;
    if (err) {
      ::unlink(tmp_.c_str());
      tmp_.clear();
      Fail(path_, "cannot write", err);
    }
    tmp_.clear();
    const fs::path target(path_);
    const std::string dir = target.has_parent_path() ? target.parent_path().string() : ".";
    const int dfd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
    if (dfd >= 0) {
      ::fsync(dfd);
      ::close(dfd);
    }
  }
  if (err) Fail(path_, "cannot write", err);
}

void CheckOutputPath(const std::string& path, const std::string& what) {
  if (path == "-") return;
  if (path.empty()) throw InputError(what, 0, "", "empty path (give a file name, or - for stdout)");
  if (InheritedDescriptor(path)) return;
  auto fail = [&](const std::string& why, int err = 0) {
    throw InputError(path, 0, "", what + ": " + (err ? why + ": " + std::strerror(err) : why));
  };
  struct stat st {};
  if (::lstat(path.c_str(), &st) == 0) {
    struct stat target {};
    const bool resolves = ::stat(path.c_str(), &target) == 0;
    if (resolves && S_ISDIR(target.st_mode)) fail("is a directory, not a file");
    if (resolves && ::access(path.c_str(), W_OK) != 0) fail("not writable", errno);
    if (S_ISREG(st.st_mode)) {  // replaced by rename: its directory must be writable
      const fs::path p(path);
      const std::string dir = p.has_parent_path() ? p.parent_path().string() : ".";
      if (::access(dir.c_str(), W_OK | X_OK) != 0) fail("directory " + dir + " not writable", errno);
    }
    return;
  }
  if (errno != ENOENT && errno != ENOTDIR) fail("cannot use", errno);
  // A new file: the nearest existing ancestor must be a writable directory.
  fs::path p = fs::path(path).parent_path();
  while (!p.empty()) {
    struct stat a {};
    if (::stat(p.c_str(), &a) == 0) {
      if (!S_ISDIR(a.st_mode)) fail(p.string() + " is not a directory");
      if (::access(p.c_str(), W_OK | X_OK) != 0) fail("directory " + p.string() + " not writable", errno);
      return;
    }
    if (errno != ENOENT && errno != ENOTDIR) fail("cannot use " + p.string(), errno);
    p = p.parent_path();
  }
  if (::access(".", W_OK | X_OK) != 0) fail("the current directory is not writable", errno);
}

}  // namespace dobtc
