#include "dobtc/input_file.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include "dobtc/errors.hpp"

namespace dobtc {

std::string ReadInputFile(const std::string& path, const std::string& what,
                          std::uintmax_t max_bytes) {
  if (path.empty()) throw InputError("(empty path)", 0, "", "no " + what + " given");
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC | O_NOCTTY);
  if (fd < 0)
    throw InputError(path, 0, "", "cannot open " + what + ": " + std::strerror(errno));
  struct FdCloser {
    int fd;
    ~FdCloser() { ::close(fd); }
  } closer{fd};
  struct stat st {};
  if (::fstat(fd, &st) != 0)
    throw InputError(path, 0, "", "cannot read " + what + ": " + std::strerror(errno));
  if (S_ISDIR(st.st_mode)) throw InputError(path, 0, "", "is a directory, not a " + what);
  const std::string too_big =
      "larger than " + std::to_string(max_bytes) + " bytes: not a " + what;
  if (S_ISREG(st.st_mode) && static_cast<std::uintmax_t>(st.st_size) > max_bytes)
    throw InputError(path, 0, "", too_big);
  std::string text;
  char buf[65536];
  for (;;) {
    const ssize_t n = ::read(fd, buf, sizeof buf);
    if (n < 0) {
      if (errno == EINTR) continue;
      throw InputError(path, 0, "", "cannot read " + what + ": " + std::strerror(errno));
    }
    if (n == 0) break;
    if (text.size() + static_cast<std::size_t>(n) > max_bytes) throw InputError(path, 0, "", too_big);
    text.append(buf, static_cast<std::size_t>(n));
  }
  return text;
}

}  // namespace dobtc
