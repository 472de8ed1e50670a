#pragma once
/// \file atomic_file.hpp
/// Results are written atomically: the content goes to a temporary file in the same directory,
/// is flushed, and is renamed over the target, so a reader (or a crash) never sees a
/// half-written file.

#include <string>

namespace dobtc {

/// Writes `content` to `path` atomically (temp file + rename). Creates parent directories.
/// Throws std::runtime_error naming the path on failure.
void WriteFileAtomically(const std::string& path, const std::string& content);

}  // namespace dobtc
