#pragma once
/// \file errors.hpp
/// User input errors: bad problem files, gains files and options. The message names the file,
/// the line (when known) and the key, e.g.
///   problems/x.toml:12: [simulation] h: must be > 0 (got -0.001)
/// The CLI prints it on one line and exits with status 2 (SPEC 9).

#include <stdexcept>
#include <string>

namespace dobtc {

class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
  /// "file:line: key: what" (line omitted when 0, key when empty).
  InputError(const std::string& file, int line, const std::string& key, const std::string& what)
      : std::runtime_error(Format(file, line, key, what)) {}

  static std::string Format(const std::string& file, int line, const std::string& key,
                            const std::string& what) {
    std::string s = file;
    if (line > 0) s += ":" + std::to_string(line);
    s += ": ";
    if (!key.empty()) s += key + ": ";
    return s + what;
  }
};

}  // namespace dobtc
