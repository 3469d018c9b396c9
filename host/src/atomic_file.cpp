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

void write_file_atomically(const std::string& path, const std::string& content) {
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
  if (std::rename(name.c_str(), path.c_str()) != 0) {
    const std::string message = path + ": rename failed: " + std::strerror(errno);
    ::unlink(name.c_str());
    throw RuntimeFailure(message);
  }
}

}  // namespace hycol
