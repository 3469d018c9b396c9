#include "test_support.hpp"

#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace fs = std::filesystem;

namespace hycol::test {

std::string example_robot_data_dir() {
  const fs::path dir = fs::path(HYCOL_SHARED_DIR) / "robots" / "example-robot-data";
  std::error_code ec;
  return fs::is_directory(dir / "robots" / "solo_description", ec) ? dir.lexically_normal().string() : "";
}

bool in_ci() {
  const char* ci = std::getenv("CI");
  return ci != nullptr && std::string(ci) == "true";
}

std::string source_path(const std::string& relative) { return (fs::path(HYCOL_SOURCE_DIR) / relative).string(); }
std::string data_path(const std::string& relative) { return (fs::path(HYCOL_TEST_DATA_DIR) / relative).string(); }
std::string solo12_config() { return source_path("host/robots/solo12/robot.yaml"); }
std::string bundled_config() { return source_path("host/robots/hookquad/robot.yaml"); }

namespace {
std::string read_all(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}
std::string quote(const std::string& arg) {
  std::string q = "'";
  for (char c : arg) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}
}  // namespace

CliResult run_cli(const std::vector<std::string>& args, const std::vector<std::string>& env) {
  const std::string dir = temp_dir("cli");
  std::string command = env.empty() ? "" : "env";
  for (const auto& e : env) command += " " + quote(e);
  command += (command.empty() ? "" : " ") + quote(HYCOL_CLI_PATH);
  for (const auto& a : args) command += " " + quote(a);
  command += " >" + quote(dir + "/out") + " 2>" + quote(dir + "/err") + " </dev/null";
  const int status = std::system(command.c_str());
  CliResult r{WIFEXITED(status) ? WEXITSTATUS(status) : -1, read_all(dir + "/out"), read_all(dir + "/err")};
  return r;
}

std::string temp_dir(const std::string& name) {
  static int counter = 0;
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  std::string test = info ? std::string(info->test_suite_name()) + "." + info->name() : "global";
  const fs::path dir = fs::temp_directory_path() / ("hycol-test-" + std::to_string(::getpid())) /
                       (test + "-" + name + "-" + std::to_string(counter++));
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir.string();
}

std::string read_file(const std::string& path) { return read_all(path); }

std::string sci(double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3g", x);
  return buf;
}

void write_file(const std::string& path, const std::string& content) {
  fs::create_directories(fs::path(path).parent_path());
  std::ofstream out(path, std::ios::binary);
  out << content;
}

}  // namespace hycol::test
