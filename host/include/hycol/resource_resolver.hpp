// Turns the file names of a robot description (package://, file://, relative)
// into paths on this machine.
#pragma once

#include <string>
#include <vector>

namespace hycol {

class ResourceResolver {
 public:
  // Sources are searched in the order they were added; the first match wins.
  // `origin` says where the mapping came from, for error messages.
  void add_package(const std::string& name, const std::string& dir, const std::string& origin);
  // Every folder of a ROS_PACKAGE_PATH-style list (':'-separated). A package
  // NAME is found as DIR/NAME, or as DIR itself when DIR's last component is NAME.
  void add_search_path_list(const std::string& list, const std::string& origin);

  // `uri` as written in `referring_file`; relative paths and file:// paths
  // without a leading '/' are relative to that file's folder. Throws
  // InputError naming the referring file when the package is unknown.
  std::string resolve(const std::string& uri, const std::string& referring_file) const;

  // Folder of package `name`, or "" when none is known.
  std::string find_package(const std::string& name) const;

  // "NAME=DIR" as given on the command line; throws InputError when malformed.
  static std::pair<std::string, std::string> parse_mapping(const std::string& text);

 private:
  struct Entry {
    std::string name;  // empty for a search folder
    std::string dir;
    std::string origin;
  };
  std::vector<Entry> entries_;
};

}  // namespace hycol
