// Files written so that a reader sees the old content or the new, never half.
#pragma once

#include <string>

namespace hycol {

// Writes `content` to a temporary file beside `path`, flushes it to disk and
// renames it over `path`. Throws RuntimeFailure naming the path on failure.
void write_file_atomically(const std::string& path, const std::string& content);

}  // namespace hycol
