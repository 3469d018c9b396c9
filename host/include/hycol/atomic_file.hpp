// Files written so that a reader sees the old content or the new, never half.
#pragma once

#include <string>
#include <utility>
#include <vector>

namespace hycol {

// Writes `content` to a temporary file beside `path`, flushes it to disk and
// renames it over `path`. Throws RuntimeFailure naming the path on failure.
void write_file_atomically(const std::string& path, const std::string& content);

// A set of files (path, content) that belong together: every file is written
// and flushed beside its target first, then all are renamed, so a failure
// while writing (a full disk, say) leaves every target as it was.
void write_files_atomically(const std::vector<std::pair<std::string, std::string>>& files);

}  // namespace hycol
