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
    std::string s = OneLine(file);
    if (line > 0) s += ":" + std::to_string(line);
    s += ": ";
    if (!key.empty()) s += OneLine(key) + ": ";
    return s + OneLine(what);
  }

  /// `text` with control characters escaped (\n, \t, \r, \xNN), so that an error naming a
  /// hostile key, value or path stays one line on stderr.
  static std::string OneLine(const std::string& text) {
    std::string out;
    out.reserve(text.size());
    for (const char c : text) {
      const unsigned char u = static_cast<unsigned char>(c);
      if (c == '\n') {
        out += "\\n";
      } else if (c == '\t') {
        out += "\\t";
      } else if (c == '\r') {
        out += "\\r";
      } else if (u < 0x20 || u == 0x7f) {
        static const char kHex[] = "0123456789abcdef";
        out += "\\x";
        out += kHex[u >> 4];
        out += kHex[u & 15];
      } else {
        out += c;
      }
    }
    return out;
  }
};

}  // namespace dobtc
