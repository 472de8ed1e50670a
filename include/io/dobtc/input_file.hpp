#pragma once
/// \file input_file.hpp
/// Reading a user's input file (problem TOML, gains JSON) with its size checked before anything
/// is allocated: a regular file by its size, anything else (a pipe, /dev/zero) by reading at
/// most one byte more than allowed.

#include <cstdint>
#include <string>

namespace dobtc {

/// The whole content of `path`. Throws InputError naming the path ("<path>: <what> is a
/// directory", "cannot open", "larger than N bytes", ...). `what` names the kind of file in
/// messages ("problem file", "gains file").
std::string ReadInputFile(const std::string& path, const std::string& what,
                          std::uintmax_t max_bytes);

}  // namespace dobtc
