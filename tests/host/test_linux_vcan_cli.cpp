// The soft-board tools' refusals that need no CAN (they come before their
// sockets): hycol-motorsim's a one-line error naming the flag, exit 2;
// hycol-softboard's a first line naming the flag, then its usage, exit 2.
#include <gtest/gtest.h>

#include <sys/wait.h>

#include <cstdlib>
#include <string>
#include <vector>

#include "test_support.hpp"

namespace {

struct ToolRun {
  int exit_code;
  std::string err;
};

ToolRun run(const std::string& command_prefix, const std::vector<std::string>& extra) {
  const std::string dir = hycol::test::temp_dir("run");
  std::string command = command_prefix;
  for (const std::string& a : extra) command += " '" + a + "'";
  command += " >/dev/null 2>'" + dir + "/err' </dev/null";
  const int status = std::system(command.c_str());
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, hycol::test::read_file(dir + "/err")};
}

ToolRun motorsim(const std::vector<std::string>& extra) {
  return run(std::string("'") + HYCOL_MOTORSIM_PATH + "' --model hookquad --urdf '" +
                 hycol::test::source_path("host/robots/hookquad/hookquad.urdf") +
                 "' --bus can0=vcan0 --bus can1=vcan1 --clock-out 1 --ack-in 0",
             extra);
}

void expect_refused(const std::vector<std::string>& args, const std::string& message) {
  const ToolRun r = motorsim(args);
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_EQ(r.err.rfind("hycol-motorsim: ", 0), 0u) << r.err;
  EXPECT_NE(r.err.find(message), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find('\n'), r.err.size() - 1) << "one line: " << r.err;
}

TEST(MotorsimCli, BadArgumentsAreOneLineErrorsNamingTheFlag) {
  const std::string dir = hycol::test::temp_dir("plans");
  hycol::test::write_file(dir + "/empty.json", "{}");
  hycol::test::write_file(dir + "/broken.json", "{\"buses\": [");
  expect_refused({"--model", "nope"}, "--model: no generated gateway configuration 'nope'");
  expect_refused({"--plan", dir + "/missing.json"}, "--plan: " + dir + "/missing.json: cannot read");
  expect_refused({"--plan", dir + "/empty.json"}, "not a bus plan (hycol busplan --json)");
  expect_refused({"--plan", dir + "/broken.json"}, "not a bus plan (hycol busplan --json)");
  expect_refused({"--reply-latency-us", "-5"}, "--reply-latency-us: a number of µs in [0, 1e6], got '-5'");
  expect_refused({"--reply-latency-us", "5x"}, "--reply-latency-us");
  expect_refused({"--bridge", "host=vcanp"}, "--bridge: expected host=CONTROLLER_IFACE,GATEWAY_IFACE");
  expect_refused({"--bridge", "can0=a,b"}, "(the host bus)");
  expect_refused({"--bridge", "host=,vcanh"}, "--bridge: expected");
  expect_refused({"--no-contact", "NO_SUCH_LINK"}, "--no-contact: ");
  expect_refused({"--no-contact", "NO_SUCH_LINK"}, "has no body 'NO_SUCH_LINK'");
  expect_refused({"--contacts", "maybe"}, "--contacts: on or off");
  expect_refused({"--mute", "3"}, "--mute: expected JOINT@T_US");
}

TEST(SoftboardCli, BadArgumentsNameTheFlagFirst) {
  const std::string dir = hycol::test::temp_dir("softboard");
  auto refused = [&](const std::vector<std::string>& args, const std::string& first_line) {
    const ToolRun r = run(std::string("'") + HYCOL_SOFTBOARD_PATH + "'", args);
    EXPECT_EQ(r.exit_code, 2) << r.err;
    EXPECT_EQ(r.err.substr(0, r.err.find('\n')), "hycol-softboard: " + first_line) << r.err;
  };
  const std::vector<std::string> buses = {"--bus", "can0=vcan0", "--bus", "can1=vcan1", "--bus", "host=vcanh"};
  auto with = [&](std::vector<std::string> extra) {
    std::vector<std::string> a = {"--model", "hookquad"};
    a.insert(a.end(), buses.begin(), buses.end());
    a.insert(a.end(), extra.begin(), extra.end());
    return a;
  };
  refused({"--bus", "can0=vcan0"}, "--model is required");
  refused({"--model", "nope"}, "--model: no generated gateway configuration 'nope'");
  refused(with({"--ticks", "0"}), "--ticks: a positive integer");
  refused(with({"--fifo", "100"}), "--fifo: a priority 1..99");
  refused(with({"--safety", "maybe"}), "--safety: on or off");
  refused(with({"--ack", "4"}), "--ack needs a simulated clock (--clock FD)");
  refused(with({"--clock", "soon"}), "--clock: 'real' or a file descriptor");
  refused(with({"--csv", dir + "/no/such/folder/x.csv"}),
          "--csv " + dir + "/no/such/folder/x.csv: No such file or directory");
  refused(with({"--frobnicate"}), "unknown or incomplete argument '--frobnicate'");
}

}  // namespace
