// ResourceResolver: package://, file:// and relative file names.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "hycol/error.hpp"
#include "hycol/resource_resolver.hpp"
#include "test_support.hpp"

namespace fs = std::filesystem;
using hycol::InputError;
using hycol::test::input_error;
using hycol::ResourceResolver;
using hycol::test::temp_dir;

namespace {

std::string norm(const fs::path& p) { return p.lexically_normal().string(); }


TEST(ResourceResolver, PackageUrlWithAddPackage) {
  const std::string dir = temp_dir("pkg");
  ResourceResolver r;
  r.add_package("my_robot", dir, "test");
  EXPECT_EQ(r.find_package("my_robot"), dir);
  EXPECT_EQ(r.resolve("package://my_robot/meshes/a.stl", "/elsewhere/robot.urdf"), norm(fs::path(dir) / "meshes/a.stl"));
  // Normalised: "." and ".." in the URL are folded.
  EXPECT_EQ(r.resolve("package://my_robot/meshes/./x/../b.stl", "/elsewhere/robot.urdf"),
            norm(fs::path(dir) / "meshes/b.stl"));
  // The package itself.
  EXPECT_EQ(r.resolve("package://my_robot", "/elsewhere/robot.urdf"), dir);
  // A package does not need to exist on disk to be mapped explicitly.
  r.add_package("virtual", "/no/such/dir", "test");
  EXPECT_EQ(r.resolve("package://virtual/m.dae", "/x/r.urdf"), "/no/such/dir/m.dae");
}

TEST(ResourceResolver, FirstAddedWins) {
  ResourceResolver r;
  r.add_package("p", "/first", "a");
  r.add_package("p", "/second", "b");
  r.add_package("q", "/only_q", "c");
  EXPECT_EQ(r.find_package("p"), "/first");
  EXPECT_EQ(r.resolve("package://p/f.stl", "/x/r.urdf"), "/first/f.stl");
  EXPECT_EQ(r.resolve("package://q/f.stl", "/x/r.urdf"), "/only_q/f.stl");
}

TEST(ResourceResolver, ExplicitPackageBeforeSearchPathAndViceVersa) {
  const std::string root = temp_dir("search");
  fs::create_directories(fs::path(root) / "p");
  {
    ResourceResolver r;
    r.add_package("p", "/explicit", "--package-path");
    r.add_search_path_list(root, "ROS_PACKAGE_PATH");
    EXPECT_EQ(r.find_package("p"), "/explicit");
  }
  {
    ResourceResolver r;
    r.add_search_path_list(root, "ROS_PACKAGE_PATH");
    r.add_package("p", "/explicit", "--package-path");
    EXPECT_EQ(r.find_package("p"), (fs::path(root) / "p").string());
  }
}

TEST(ResourceResolver, SearchPathListDirSlashName) {
  const std::string a = temp_dir("a"), b = temp_dir("b");
  fs::create_directories(fs::path(b) / "pkg_b" / "meshes");
  fs::create_directories(fs::path(a) / "pkg_a");
  ResourceResolver r;
  // Empty items (leading, doubled, trailing ':') are ignored.
  r.add_search_path_list(":" + a + "::" + b + ":", "ROS_PACKAGE_PATH");
  EXPECT_EQ(r.find_package("pkg_b"), (fs::path(b) / "pkg_b").string());
  EXPECT_EQ(r.find_package("pkg_a"), (fs::path(a) / "pkg_a").string());
  EXPECT_EQ(r.resolve("package://pkg_b/meshes/m.stl", "/x/r.urdf"), norm(fs::path(b) / "pkg_b/meshes/m.stl"));
  // DIR/NAME must exist: a search folder is not a wildcard.
  EXPECT_EQ(r.find_package("pkg_c"), "");
}

TEST(ResourceResolver, SearchPathListEarlierFolderWins) {
  const std::string a = temp_dir("a"), b = temp_dir("b");
  fs::create_directories(fs::path(a) / "pkg");
  fs::create_directories(fs::path(b) / "pkg");
  ResourceResolver r;
  r.add_search_path_list(b + ":" + a, "ROS_PACKAGE_PATH");
  EXPECT_EQ(r.find_package("pkg"), (fs::path(b) / "pkg").string());
}

TEST(ResourceResolver, SearchPathListDirWhoseBasenameIsName) {
  const std::string root = temp_dir("base");
  const std::string pkg = (fs::path(root) / "example-robot-data").string();
  fs::create_directories(pkg);
  {
    ResourceResolver r;
    r.add_search_path_list(pkg, "ROS_PACKAGE_PATH");
    EXPECT_EQ(r.find_package("example-robot-data"), pkg);
    EXPECT_EQ(r.resolve("package://example-robot-data/robots/x.urdf", "/y/z.urdf"), norm(fs::path(pkg) / "robots/x.urdf"));
    EXPECT_EQ(r.find_package("example"), "");
  }
  {
    // With a trailing slash.
    ResourceResolver r;
    r.add_search_path_list(pkg + "/", "ROS_PACKAGE_PATH");
    EXPECT_EQ(r.resolve("package://example-robot-data/robots/x.urdf", "/y/z.urdf"), norm(fs::path(pkg) / "robots/x.urdf"));
  }
}

TEST(ResourceResolver, FileUrls) {
  ResourceResolver r;
  EXPECT_EQ(r.resolve("file:///abs/meshes/a.stl", "/robots/r/robot.urdf"), "/abs/meshes/a.stl");
  EXPECT_EQ(r.resolve("file:///abs/x/../a.stl", "/robots/r/robot.urdf"), "/abs/a.stl");
  // file:// without a leading '/' is relative to the referring file's folder.
  EXPECT_EQ(r.resolve("file://meshes/a.stl", "/robots/r/robot.urdf"), "/robots/r/meshes/a.stl");
  EXPECT_EQ(r.resolve("file://../common/a.stl", "/robots/r/robot.urdf"), "/robots/common/a.stl");
}

TEST(ResourceResolver, PlainPaths) {
  ResourceResolver r;
  EXPECT_EQ(r.resolve("meshes/a.stl", "/robots/r/robot.urdf"), "/robots/r/meshes/a.stl");
  EXPECT_EQ(r.resolve("./a.stl", "/robots/r/robot.urdf"), "/robots/r/a.stl");
  EXPECT_EQ(r.resolve("../../a.stl", "/robots/r/robot.urdf"), "/a.stl");
  EXPECT_EQ(r.resolve("/abs/a.stl", "/robots/r/robot.urdf"), "/abs/a.stl");
  // A relative referring file gives a path relative to the same place.
  EXPECT_EQ(r.resolve("meshes/a.stl", "robots/r/robot.urdf"), "robots/r/meshes/a.stl");
  // Nothing is looked up in the current directory.
  EXPECT_EQ(r.resolve("a.stl", "/robots/r/robot.urdf"), "/robots/r/a.stl");
}

TEST(ResourceResolver, UnknownPackageNamesPackageAndReferringFile) {
  ResourceResolver r;
  r.add_package("known", "/k", "test");
  const std::string what = input_error([&] { r.resolve("package://nope/meshes/a.stl", "/robots/r/robot.urdf"); });
  EXPECT_NE(what.find("'nope'"), std::string::npos) << what;
  EXPECT_EQ(what.rfind("/robots/r/robot.urdf", 0), 0u) << "starts with the referring file: " << what;
  EXPECT_NE(what.find("package://nope/meshes/a.stl"), std::string::npos) << what;
  EXPECT_NE(what.find("--package-path nope=DIR"), std::string::npos) << "says how to fix it: " << what;
  EXPECT_EQ(what.find('\n'), std::string::npos);
  EXPECT_EQ(r.find_package("nope"), "");
}

TEST(ResourceResolver, MalformedUrls) {
  ResourceResolver r;
  std::string what = input_error([&] { r.resolve("package:///meshes/a.stl", "/r/robot.urdf"); });
  EXPECT_NE(what.find("/r/robot.urdf"), std::string::npos) << what;
  EXPECT_NE(what.find("package:///meshes/a.stl"), std::string::npos) << what;
  what = input_error([&] { r.resolve("file://", "/r/robot.urdf"); });
  EXPECT_NE(what.find("/r/robot.urdf"), std::string::npos) << what;
  what = input_error([&] { r.resolve("", "/r/robot.urdf"); });
  EXPECT_NE(what.find("/r/robot.urdf"), std::string::npos) << what;
}

TEST(ResourceResolver, ParseMapping) {
  EXPECT_EQ(ResourceResolver::parse_mapping("pkg=/some/dir"), std::make_pair(std::string("pkg"), std::string("/some/dir")));
  EXPECT_EQ(ResourceResolver::parse_mapping("a=rel/dir"), std::make_pair(std::string("a"), std::string("rel/dir")));
  // Only the first '=' separates.
  EXPECT_EQ(ResourceResolver::parse_mapping("a=b=c"), std::make_pair(std::string("a"), std::string("b=c")));
}

TEST(ResourceResolver, ParseMappingErrors) {
  for (const std::string text : {"", "pkg", "=dir", "pkg=", "="}) {
    SCOPED_TRACE("'" + text + "'");
    const std::string what = input_error([&] { ResourceResolver::parse_mapping(text); });
    EXPECT_NE(what.find("NAME=DIR"), std::string::npos) << what;
    EXPECT_NE(what.find("'" + text + "'"), std::string::npos) << "quotes the input: " << what;
    EXPECT_NE(what.find("--package-path"), std::string::npos) << what;
  }
}

}  // namespace
