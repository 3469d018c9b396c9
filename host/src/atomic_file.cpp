#include "hycol/atomic_file.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>

#include "hycol/error.hpp"

namespace hycol {

namespace {

// `content` in a flushed temporary file beside `path`; its name.
std::string write_temporary(const std::string& path, const std::string& content) {
  const std::filesystem::path target(path);
  const std::string temp = (target.parent_path() / ("." + target.filename().string() + ".tmp-XXXXXX")).string();
  std::string name = temp;
  const int fd = ::mkstemp(name.data());
  if (fd < 0) throw RuntimeFailure(path + ": cannot create a temporary file: " + std::strerror(errno));
  auto fail = [&](const char* what) {
    const std::string message = path + ": " + what + ": " + std::strerror(errno);
    ::close(fd);
    ::unlink(name.c_str());
    throw RuntimeFailure(message);
  };
  std::size_t written = 0;
  while (written < content.size()) {
    const ssize_t n = ::write(fd, content.data() + written, content.size() - written);
    if (n < 0) {
      if (errno == EINTR) continue;
      fail("write failed");
    }
    written += static_cast<std::size_t>(n);
  }
  if (::fchmod(fd, 0644) != 0) fail("chmod failed");
  if (::fsync(fd) != 0) fail("fsync failed");
  if (::close(fd) != 0) {
    ::unlink(name.c_str());
    throw RuntimeFailure(path + ": close failed: " + std::strerror(errno));
  }
  return name;
}

void rename_over(const std::string& temporary, const std::string& path) {
  if (std::rename(temporary.c_str(), path.c_str()) != 0) {
    const std::string message = path + ": rename failed: " + std::strerror(errno);
    ::unlink(temporary.c_str());
    throw RuntimeFailure(message);
  }
}

}  // namespace

void write_file_atomically(const std::string& path, const std::string& content) {
  rename_over(write_temporary(path, content), path);
}

void write_files_atomically(const std::vector<std::pair<std::string, std::string>>& files) {
  std::vector<std::string> temporaries;
  try {
    for (const auto& [path, content] : files) temporaries.push_back(write_temporary(path, content));
  } catch (...) {
    for (const std::string& t : temporaries) ::unlink(t.c_str());
    throw;
  }
  for (std::size_t i = 0; i < files.size(); ++i) rename_over(temporaries[i], files[i].first);
}

}  // namespace hycol
