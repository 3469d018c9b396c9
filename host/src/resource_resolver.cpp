#include "hycol/resource_resolver.hpp"

#include <filesystem>

#include "hycol/error.hpp"

namespace fs = std::filesystem;

namespace hycol {

void ResourceResolver::add_package(const std::string& name, const std::string& dir, const std::string& origin) {
  entries_.push_back({name, dir, origin});
}

void ResourceResolver::add_search_path_list(const std::string& list, const std::string& origin) {
  std::size_t start = 0;
  while (start <= list.size()) {
    const std::size_t end = std::min(list.find(':', start), list.size());
    if (end > start) entries_.push_back({"", list.substr(start, end - start), origin});
    start = end + 1;
  }
}

std::string ResourceResolver::find_package(const std::string& name) const {
  for (const Entry& e : entries_) {
    if (!e.name.empty()) {
      if (e.name == name) return e.dir;
      continue;
    }
    std::error_code ec;
    const fs::path dir(e.dir);
    if (fs::is_directory(dir / name, ec)) return (dir / name).string();
    if (dir.filename() == name || (dir.filename().empty() && dir.parent_path().filename() == name)) return e.dir;
  }
  return "";
}

std::pair<std::string, std::string> ResourceResolver::parse_mapping(const std::string& text) {
  const auto eq = text.find('=');
  if (eq == std::string::npos || eq == 0 || eq + 1 == text.size())
    throw InputError("--package-path: expected NAME=DIR, got '" + text + "'");
  return {text.substr(0, eq), text.substr(eq + 1)};
}

std::string ResourceResolver::resolve(const std::string& uri, const std::string& referring_file) const {
  const fs::path base = fs::path(referring_file).parent_path();
  static const std::string kPackage = "package://";
  static const std::string kFile = "file://";
  if (uri.rfind(kPackage, 0) == 0) {
    const std::string rest = uri.substr(kPackage.size());
    const auto slash = rest.find('/');
    const std::string name = rest.substr(0, slash);
    if (name.empty()) throw InputError(referring_file + ": malformed package URL '" + uri + "'");
    const std::string dir = find_package(name);
    if (dir.empty())
      throw InputError(referring_file + ": unknown package '" + name + "' in '" + uri +
                       "' (give --package-path " + name + "=DIR, package_paths in the robot config, or ROS_PACKAGE_PATH)");
    if (slash == std::string::npos) return dir;
    return (fs::path(dir) / rest.substr(slash + 1)).lexically_normal().string();
  }
  std::string path = uri;
  if (uri.rfind(kFile, 0) == 0) path = uri.substr(kFile.size());
  if (path.empty()) throw InputError(referring_file + ": empty file name");
  const fs::path p(path);
  if (p.is_absolute()) return p.lexically_normal().string();
  return (base / p).lexically_normal().string();
}

}  // namespace hycol
