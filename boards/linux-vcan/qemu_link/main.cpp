// hycol-qemu-link: the soft-board's place in the simulated world of #8 taken
// by the gateway's ARM binary under QEMU (docs/qemu-slcan.md). Inside
// user-mode Linux it forwards each motor bus between the simulator's side
// (vcan0) and the board's SLCAN line (slcan0, Linux's slcan on /dev/ttyS0),
// bridges the host bus (vcanh) to the control line (/dev/ttyS2, hycol's SLCAN
// FD lines), and turns the simulator's clock into the control line's sync
// lines: the board ticks in simulated time, whatever the emulator's speed.
//
//   hycol-qemu-link --model NAME --bus can0=vcan0:LINE0 --bus can1=vcan1:LINE1 --bus host=vcanh
//                   --control TTY --clock FD --ack FD [--safety on|off] [--csv FILE] [--ticks N]
//                   [--quiet] [--instructions FILE] [--timeout SECONDS]
//
// --bus          every bus of the model's configuration: a motor bus as
//                BUS=SIM:LINE, the host bus as host=IFACE (CAN FD, MTU 72).
//                LINE: a SocketCAN interface (slcan0, Linux's slcan on the
//                UART's tty), or the tty itself (a path: /dev/ttyS0), on
//                which the link speaks SLCAN itself (C, S8, O at start, then
//                t/T lines). Inside user-mode Linux use the tty: slcan.ko
//                stalls after a frame until UML takes a SIGIO, which a
//                socket's write space does not raise (2 frames a tick to a
//                line deadlock the first tick).
// --control      the control line's tty (set raw here)
// --clock, --ack as hycol-softboard's: a tick per line read from FD (its
//                time in µs), "TICK STATE FAULTS" written to FD after it
// --safety       off: M0 before the first sync (the comparison runs)
// --csv          the board's R rows as hycol-softboard's --csv
// --instructions the instructions of each tick (A lines), one a line
// --timeout      the longest wait for the board, wall seconds (default 5):
//                beyond it the run fails, naming the line
//
// Per clock line: the frames pending on the simulator's sides are forwarded
// (counting those written to each motor line), then Y<time>,<n0>,<n1> goes
// to the control line; the link reads the control line (host frames to
// vcanh, R rows to --csv) up to the tick's A, reads each motor line until the
// A's m0/m1 frames have arrived, forwards them and acks the simulator. At the
// clock's end (or --ticks): Q, the board's F line, the counters to stdout.
//
// Exit: 0 after a clean run; 2 for bad arguments or an interface or tty that
// cannot be opened (one line naming it); 1 when the board failed (a timeout,
// a line out of the protocol, an E line, board_errors > 0, a --csv write).
#include <fcntl.h>
#include <poll.h>
#include <sys/socket.h>
#include <termios.h>
#include <time.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cinttypes>
#include <cstdarg>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <string_view>
#include <vector>

extern "C" {
#include "hycol/can/slcan.h"
#include "linux_vcan/socketcan.h"
#include "softboard_models.h"
}

namespace {

constexpr const char* kTool = "hycol-qemu-link";
constexpr std::size_t kFaultKinds = HYCOL_GW_FAULT_KINDS;
const char* const kFaultNames[kFaultKinds] = {"tables",        "host_timeout", "host_invalid",
                                              "reply_timeout", "reply_invalid", "driver",
                                              "model",         "send",          "receive"};
const char* const kStateNames[4] = {"BOOT", "WAIT_DRIVERS", "ARMED", "SAFE"};

const char* state_name(uint64_t s) { return s < 4 ? kStateNames[s] : "?"; }

int usage(const std::string& why) {
  std::fprintf(stderr, "%s: %s\n", kTool, why.c_str());
  std::fprintf(stderr,
               "usage: %s --model NAME --bus BUS=SIM:LINE... --bus host=IFACE --control TTY --clock FD --ack FD "
               "[--safety on|off] [--csv FILE] [--ticks N] [--quiet] [--instructions FILE] [--timeout SECONDS]\n"
               "models:",
               kTool);
  for (std::size_t i = 0; i < softboard_model_count; ++i) std::fprintf(stderr, " %s", softboard_models[i].name);
  std::fprintf(stderr, "\n");
  return 2;
}

[[noreturn]] void die(const char* fmt, ...) __attribute__((format(printf, 1, 2)));
void die(const char* fmt, ...) {
  std::fprintf(stderr, "%s: ", kTool);
  va_list ap;
  va_start(ap, fmt);
  std::vfprintf(stderr, fmt, ap);
  va_end(ap);
  std::fprintf(stderr, "\n");
  std::fflush(stdout);
  std::exit(1);
}

bool parse_u64(std::string_view s, uint64_t* out, int base = 10) {
  if (s.empty() || s.size() > 20) return false;
  uint64_t v = 0;
  for (const char c : s) {
    int d;
    if (c >= '0' && c <= '9')
      d = c - '0';
    else if (base == 16 && c >= 'a' && c <= 'f')
      d = c - 'a' + 10;
    else if (base == 16 && c >= 'A' && c <= 'F')
      d = c - 'A' + 10;
    else
      return false;
    const uint64_t next = v * static_cast<uint64_t>(base) + static_cast<uint64_t>(d);
    if (next / static_cast<uint64_t>(base) != v) return false;  // overflow
    v = next;
  }
  *out = v;
  return true;
}

bool parse_float_bits(std::string_view s, float* out) {
  uint64_t bits = 0;
  if (s.size() != 8 || !parse_u64(s, &bits, 16)) return false;
  const uint32_t b = static_cast<uint32_t>(bits);
  std::memcpy(out, &b, sizeof *out);
  return true;
}

std::vector<std::string_view> split(std::string_view s) {
  std::vector<std::string_view> out;
  std::size_t at = 0;
  for (;;) {
    const std::size_t comma = s.find(',', at);
    out.push_back(s.substr(at, comma == std::string_view::npos ? std::string_view::npos : comma - at));
    if (comma == std::string_view::npos) return out;
    at = comma + 1;
  }
}

uint64_t monotonic_ms() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<uint64_t>(ts.tv_sec) * 1000u + static_cast<uint64_t>(ts.tv_nsec) / 1000000u;
}

// Writes all of buf to a (possibly non-blocking) fd, polling when it is full.
bool write_all(int fd, const char* buf, std::size_t len, int timeout_ms) {
  while (len > 0) {
    const ssize_t n = write(fd, buf, len);
    if (n > 0) {
      buf += n;
      len -= static_cast<std::size_t>(n);
      continue;
    }
    if (n < 0 && errno == EINTR) continue;
    if (n < 0 && (errno == EAGAIN || errno == EWOULDBLOCK)) {
      pollfd p{fd, POLLOUT, 0};
      if (poll(&p, 1, timeout_ms) <= 0) return false;
      continue;
    }
    return false;
  }
  return true;
}

// A CAN interface: its socket (the helper's, non-blocking) and batched
// reads and writes (recvmmsg / sendmmsg: one system call for many frames).
struct Iface {
  std::string name;
  socketcan_bus bus{-1, false, 0u, 0u};  // fd -1 until opened
  std::vector<hycol_can_frame> out;  // frames to write

  // Reads every pending frame into *into; the count read, or -1 on an error.
  int drain(std::vector<hycol_can_frame>* into) {
    constexpr unsigned kBatch = 32;
    canfd_frame k[kBatch];
    iovec iov[kBatch];
    mmsghdr msg[kBatch];
    int total = 0;
    for (;;) {
      for (unsigned i = 0; i < kBatch; ++i) {
        iov[i].iov_base = &k[i];
        iov[i].iov_len = sizeof k[i];
        std::memset(&msg[i], 0, sizeof msg[i]);
        msg[i].msg_hdr.msg_iov = &iov[i];
        msg[i].msg_hdr.msg_iovlen = 1;
      }
      const int n = recvmmsg(bus.fd, msg, kBatch, MSG_DONTWAIT, nullptr);
      if (n < 0) {
        if (errno == EINTR) continue;
        if (errno == EAGAIN || errno == EWOULDBLOCK) return total;
        return -1;
      }
      for (int i = 0; i < n; ++i) {
        hycol_can_frame f{};
        const int32_t rc = socketcan_from_kernel(&k[i], msg[i].msg_len, &f);
        if (rc == 1) {
          into->push_back(f);
          ++total;
        } else if (rc == SOCKETCAN_ERR_BUS) {
          ++bus.error_frames;
          bus.last_error_id = k[i].can_id;
        } else {
          ++unusable;
        }
      }
      if (n < static_cast<int>(kBatch)) return total;
    }
  }

  // Writes the queued frames (retrying a full queue for up to timeout_ms);
  // false when it could not.
  bool flush(int timeout_ms) {
    std::size_t at = 0;
    uint64_t deadline = 0;  // read the clock only when the queue is full (a system call in UML)
    while (at < out.size()) {
      constexpr std::size_t kBatch = 32;
      canfd_frame k[kBatch];
      iovec iov[kBatch];
      mmsghdr msg[kBatch];
      const std::size_t n = std::min(kBatch, out.size() - at);
      for (std::size_t i = 0; i < n; ++i) {
        uint32_t size = 0;
        if (socketcan_to_kernel(&out[at + i], &k[i], &size) != 0 || (size == CANFD_MTU && !bus.fd_frames)) {
          std::fprintf(stderr, "%s: %s: a frame the interface cannot carry (id 0x%x, len %u)\n", kTool,
                       name.c_str(), static_cast<unsigned>(out[at + i].id), static_cast<unsigned>(out[at + i].len));
          return false;
        }
        iov[i].iov_base = &k[i];
        iov[i].iov_len = size;
        std::memset(&msg[i], 0, sizeof msg[i]);
        msg[i].msg_hdr.msg_iov = &iov[i];
        msg[i].msg_hdr.msg_iovlen = 1;
      }
      const int sent = sendmmsg(bus.fd, msg, static_cast<unsigned>(n), MSG_DONTWAIT);
      if (sent > 0) {
        at += static_cast<std::size_t>(sent);
        continue;
      }
      if (sent < 0 && errno == EINTR) continue;
      if (sent < 0 && (errno == EAGAIN || errno == EWOULDBLOCK || errno == ENOBUFS) &&
          (deadline == 0 ? (deadline = monotonic_ms() + static_cast<uint64_t>(timeout_ms)) != 0 : monotonic_ms() < deadline)) {
        ++busy;
        const timespec ts{0, 200000};  // the queue (txqueuelen) drains at the line's pace; not pollable
        nanosleep(&ts, nullptr);
        continue;
      }
      std::fprintf(stderr, "%s: %s: write failed: %s\n", kTool, name.c_str(), std::strerror(errno));
      return false;
    }
    out.clear();
    return true;
  }

  uint32_t unusable = 0;  // remote frames, wrong sizes
  uint32_t busy = 0;      // writes retried on a full queue
};

// A tty set raw (cfmakeraw), blocking, VMIN 0 and VTIME vtime: a read
// returns what has arrived, or waits up to vtime tenths of a second for a
// byte and returns 0 (one system call a chunk: they cost ~45 µs in UML).
// The fd, or -1 with *why.
int open_raw_tty(const char* path, int vtime, std::string* why) {
  const int fd = open(path, O_RDWR | O_NOCTTY | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) {
    *why = std::strerror(errno);
    return -1;
  }
  termios tio{};
  if (tcgetattr(fd, &tio) != 0) {
    *why = std::string("not a tty: ") + std::strerror(errno);
    close(fd);
    return -1;
  }
  cfmakeraw(&tio);
  tio.c_cflag |= CLOCAL | CREAD;
  tio.c_cc[VMIN] = 0;
  tio.c_cc[VTIME] = static_cast<cc_t>(vtime);
  if (tcsetattr(fd, TCSANOW, &tio) != 0 || fcntl(fd, F_SETFL, fcntl(fd, F_GETFL) & ~O_NONBLOCK) != 0) {
    *why = std::string("cannot set it raw: ") + std::strerror(errno);
    close(fd);
    return -1;
  }
  return fd;
}

// A motor bus: the simulator's side, and the board's line either as a
// SocketCAN interface (slcan0: Linux's slcan on the tty) or as the tty
// itself (/dev/ttyS0), on which the link speaks SLCAN (t/T lines) itself.
struct MotorBus {
  std::string bus_name;
  Iface sim, line;  // line.bus unused with a tty (line.name: its path)
  int tty = -1;
  std::string tty_in;    // bytes read from the tty, not yet a whole line
  uint32_t tty_bad = 0;  // lines from the tty that are no classic frame (the answers to C/S8/O are empty)
  uint64_t to_line_since_sync = 0, to_line_total = 0;  // n of the next sync
  uint64_t expected = 0, received = 0;  // frames from the line: the A lines' m sum, and read

  int line_fd() const { return tty >= 0 ? tty : line.bus.fd; }

  bool line_flush(int timeout_ms) {
    if (tty < 0) return line.flush(timeout_ms);
    std::string buf;
    for (const hycol_can_frame& f : line.out) {
      char l[HYCOL_SLCAN_MAX_LINE];
      const int32_t n = hycol_slcan_encode(&f, l, sizeof l);
      if (n <= 0 || (f.flags & HYCOL_CAN_FD) != 0u) {
        std::fprintf(stderr, "%s: %s: a frame SLCAN cannot carry (id 0x%x, len %u)\n", kTool, line.name.c_str(),
                     static_cast<unsigned>(f.id), static_cast<unsigned>(f.len));
        return false;
      }
      buf.append(l, static_cast<std::size_t>(n));
    }
    line.out.clear();
    if (buf.empty()) return true;
    return write_all(tty, buf.data(), buf.size(), timeout_ms);
  }

  // The frames pending on the line into *into: the count, or -1 (a read
  // error). A tty: one read, waiting up to its VTIME for a byte (-2 when
  // none came).
  int line_drain(std::vector<hycol_can_frame>* into) {
    if (tty < 0) return line.drain(into);
    int total = 0;
    for (;;) {
      char buf[4096];
      const ssize_t n = read(tty, buf, sizeof buf);
      if (n < 0 && errno == EINTR) continue;
      if (n < 0) return -1;
      if (n == 0) return -2;
      tty_in.append(buf, static_cast<std::size_t>(n));
      break;
    }
    std::size_t at = 0;
    for (std::size_t cr; (cr = tty_in.find('\r', at)) != std::string::npos; at = cr + 1) {
      std::size_t from = at;
      while (from < cr && tty_in[from] == '\n') ++from;
      if (from == cr) continue;  // an answer to a command
      hycol_can_frame f{};
      if ((tty_in[from] == 't' || tty_in[from] == 'T') &&
          hycol_slcan_decode(tty_in.data() + from, static_cast<uint32_t>(cr - from), &f) == HYCOL_SLCAN_FRAME) {
        into->push_back(f);
        ++total;
      } else if (tty_bad++ < 5) {
        std::fprintf(stderr, "%s: %s: a line that is no classic frame: '%s'\n", kTool, line.name.c_str(),
                     tty_in.substr(from, std::min<std::size_t>(cr - from, 40)).c_str());
      }
    }
    tty_in.erase(0, at);
    return total;
  }
};

// The control line: a raw tty, read in chunks, split into '\r' lines.
struct Control {
  std::string path;
  int fd = -1;
  std::string in;        // bytes read, not yet a whole line
  std::size_t scan = 0;  // in[0..scan) holds no '\r'

  // The next line (without '\r'; '\n' dropped) into *line, waiting up to
  // timeout_ms for each chunk; false on a timeout or a closed line (*why).
  bool next_line(std::string* line, int waits, const char** why) {
    int idle = 0;  // reads that timed out (VTIME) in a row
    for (;;) {
      const std::size_t cr = in.find('\r', scan);
      if (cr != std::string::npos) {
        line->clear();
        for (std::size_t i = 0; i < cr; ++i)
          if (in[i] != '\n') line->push_back(in[i]);
        in.erase(0, cr + 1);
        scan = 0;
        return true;
      }
      scan = in.size();
      char buf[4096];
      const ssize_t n = read(fd, buf, sizeof buf);
      if (n > 0) {
        in.append(buf, static_cast<std::size_t>(n));
        idle = 0;
        continue;
      }
      if (n < 0 && errno == EINTR) continue;
      if (n < 0) {
        *why = std::strerror(errno);
        return false;
      }
      if (++idle >= waits) {
        *why = "timeout (or the line was closed)";
        return false;
      }
    }
  }
};

struct Args {
  const char* model = nullptr;
  std::vector<std::string> buses;
  const char* control = nullptr;
  const char* csv = nullptr;
  const char* instructions = nullptr;
  uint64_t clock_fd = 0, ack_fd = 0, max_ticks = 0, timeout_s = 5;
  bool have_clock = false, have_ack = false, quiet = false, safety = true;
};

int parse_args(int argc, char** argv, Args* a) {
  for (int i = 1; i < argc; ++i) {
    const std::string_view arg = argv[i];
    const char* v = i + 1 < argc ? argv[i + 1] : nullptr;
    auto needs = [&](const char* what) -> int {
      return usage(std::string(arg) + ": " + what);
    };
    if (arg == "--quiet") {
      a->quiet = true;
      continue;
    }
    if (v == nullptr ||
        (arg != "--model" && arg != "--bus" && arg != "--control" && arg != "--clock" && arg != "--ack" &&
         arg != "--safety" && arg != "--csv" && arg != "--ticks" && arg != "--instructions" && arg != "--timeout"))
      return usage("unknown or incomplete argument '" + std::string(arg) + "'");
    ++i;
    if (arg == "--model") {
      a->model = v;
    } else if (arg == "--bus") {
      a->buses.emplace_back(v);
    } else if (arg == "--control") {
      if (*v == '\0') return needs("a tty");
      a->control = v;
    } else if (arg == "--clock") {
      if (!parse_u64(v, &a->clock_fd) || a->clock_fd > 1024) return needs("a file descriptor");
      a->have_clock = true;
    } else if (arg == "--ack") {
      if (!parse_u64(v, &a->ack_fd) || a->ack_fd > 1024) return needs("a file descriptor");
      a->have_ack = true;
    } else if (arg == "--safety") {
      if (std::strcmp(v, "on") != 0 && std::strcmp(v, "off") != 0) return needs("on or off");
      a->safety = std::strcmp(v, "on") == 0;
    } else if (arg == "--csv") {
      if (*v == '\0') return needs("a file name");
      a->csv = v;
    } else if (arg == "--instructions") {
      if (*v == '\0') return needs("a file name");
      a->instructions = v;
    } else if (arg == "--ticks") {
      if (!parse_u64(v, &a->max_ticks) || a->max_ticks == 0) return needs("a positive integer");
    } else if (arg == "--timeout") {
      if (!parse_u64(v, &a->timeout_s) || a->timeout_s == 0 || a->timeout_s > 3600) return needs("seconds, 1..3600");
    }
  }
  if (a->model == nullptr) return usage("--model is required");
  if (a->control == nullptr) return usage("--control is required");
  if (!a->have_clock) return usage("--clock is required (a file descriptor)");
  if (!a->have_ack) return usage("--ack is required (a file descriptor)");
  return 0;
}

int open_iface(Iface* iface, const std::string& bus_name, const std::string& name, bool need_fd) {
  iface->name = name;
  errno = 0;
  const int32_t rc = socketcan_open(&iface->bus, name.c_str());
  if (rc != 0) {
    const int e = errno;
    std::fprintf(stderr, "%s: --bus %s: %s: %s%s%s\n", kTool, bus_name.c_str(), name.c_str(),
                 rc == SOCKETCAN_ERR_INTERFACE ? "no such CAN interface" : "cannot open a CAN_RAW socket",
                 e != 0 ? ": " : "", e != 0 ? std::strerror(e) : "");
    return 2;
  }
  if (need_fd && !iface->bus.fd_frames) {
    std::fprintf(stderr, "%s: --bus %s: %s: the bus is CAN FD, the interface's MTU is not (ip link set %s mtu 72)\n",
                 kTool, bus_name.c_str(), name.c_str(), name.c_str());
    return 2;
  }
  return 0;
}

void csv_header(FILE* f, const hycol_model_f32* m) {
  std::fprintf(f, "t_us,state");
  for (uint32_t j = 0; j < m->joint_count; ++j) std::fprintf(f, ",tau_safety_%s", m->joint_names[j]);
  std::fprintf(f, ",active_pairs,capsule_min_m,capsule_pair,joint_space_min_rad,joint_space_pair\n");
}

// An R row to --csv, as hycol-softboard writes it; false when malformed.
bool csv_row(FILE* f, const hycol_model_f32* m, const std::vector<std::string_view>& v) {
  const std::size_t joints = m->joint_count;
  if (v.size() != 7 + joints) return false;
  uint64_t t = 0, state = 0, active = 0;
  if (!parse_u64(v[0], &t) || !parse_u64(v[1], &state) || state > 3) return false;
  if (!v[2].empty() && !parse_u64(v[2], &active)) return false;
  // The closest pair of a class: (index within the class, distance) or both empty.
  struct Pair {
    bool present = false;
    float d = 0;
    const char* name = nullptr;
  } pair[2];
  for (int c = 0; c < 2; ++c) {
    const std::string_view idx = v[3 + 2 * static_cast<std::size_t>(c)], d = v[4 + 2 * static_cast<std::size_t>(c)];
    if (idx.empty() && d.empty()) continue;
    uint64_t k = 0;
    const uint64_t count = c == 0 ? m->capsule_pair_count : m->joint_space_pair_count;
    if (!parse_u64(idx, &k) || k >= count || !parse_float_bits(d, &pair[c].d)) return false;
    pair[c].present = true;
    pair[c].name = m->pair_names[(c == 0 ? 0u : m->capsule_pair_count) + k];
  }
  float tau[HYCOL_MAX_JOINTS];
  if (joints > HYCOL_MAX_JOINTS) return false;
  for (std::size_t j = 0; j < joints; ++j)
    if (!parse_float_bits(v[7 + j], &tau[j])) return false;
  std::fprintf(f, "%" PRIu64 ",%s", t, state_name(state));
  for (std::size_t j = 0; j < joints; ++j) std::fprintf(f, ",%.6f", static_cast<double>(tau[j]));
  if (!v[2].empty())
    std::fprintf(f, ",%" PRIu64, active);
  else
    std::fprintf(f, ",");
  for (const Pair& p : pair) {
    if (p.present)
      std::fprintf(f, ",%.6f,%s", static_cast<double>(p.d), p.name);
    else
      std::fprintf(f, ",,");
  }
  std::fprintf(f, "\n");
  return true;
}

uint64_t percentile(const std::vector<uint64_t>& sorted, double p) {
  if (sorted.empty()) return 0;
  const std::size_t at = static_cast<std::size_t>(p * static_cast<double>(sorted.size()));
  return sorted[std::min(at, sorted.size() - 1)];
}

}  // namespace

int main(int argc, char** argv) {
  Args args;
  if (const int rc = parse_args(argc, argv, &args); rc != 0) return rc;
  const softboard_model* model = softboard_find_model(args.model);
  if (model == nullptr) return usage(std::string("--model: no generated gateway configuration '") + args.model + "'");
  const hycol_gw_config* config = model->config;
  const hycol_model_f32* m = model->model;
  const int timeout_ms = static_cast<int>(args.timeout_s * 1000u);
  // The ttys' reads wait up to VTIME (at most 25.5 s) at a time: waits of them make the timeout.
  const int vtime = static_cast<int>(std::min<uint64_t>(args.timeout_s * 10u, 250u));
  const int waits = static_cast<int>((args.timeout_s * 10u + static_cast<uint64_t>(vtime) - 1u) / static_cast<uint64_t>(vtime));

  // The buses: the motor buses in configuration order, then the host bus.
  // Every --bus checked before any interface is opened.
  for (const std::string& s : args.buses) {
    bool known = false;
    for (uint32_t b = 0; b < config->bus_count; ++b)
      known = known || s.compare(0, std::strlen(config->buses[b].name) + 1, std::string(config->buses[b].name) + "=") == 0;
    if (!known) return usage("--bus " + s + ": the configuration of " + model->name + " has no such bus");
  }
  struct Spec {
    std::string arg, name, sim, line;  // line empty: the host bus
  };
  std::vector<Spec> specs;
  std::string host_spec, host_name;
  for (uint32_t b = 0; b < config->bus_count; ++b) {
    const std::string name = config->buses[b].name;
    const std::string* spec = nullptr;
    for (const std::string& s : args.buses)
      if (s.compare(0, name.size() + 1, name + "=") == 0) spec = &s;
    const bool is_host = b == config->host_bus;
    if (spec == nullptr)
      return usage("--bus: the configuration's bus '" + name + "' has no interface (give --bus " + name +
                   (is_host ? "=IFACE)" : "=SIM:LINE)"));
    const std::string value = spec->substr(name.size() + 1);
    const std::size_t colon = value.find(':');
    if (is_host) {
      if (colon != std::string::npos || value.empty())
        return usage("--bus " + *spec + ": the host bus takes one interface (--bus " + name + "=IFACE)");
      host_spec = *spec;
      host_name = name;
      continue;
    }
    if (colon == std::string::npos || colon == 0 || colon + 1 == value.size())
      return usage("--bus " + *spec + ": a motor bus takes the simulator's side and the line (--bus " + name +
                   "=SIM:LINE)");
    if (config->buses[b].fd)
      return usage("--bus " + *spec + ": the bus is CAN FD; Linux's slcan carries classic frames only");
    specs.push_back(Spec{*spec, name, value.substr(0, colon), value.substr(colon + 1)});
  }
  std::vector<MotorBus> motors(specs.size());
  for (std::size_t k = 0; k < specs.size(); ++k) {
    MotorBus& mb = motors[k];
    mb.bus_name = specs[k].name;
    if (const int rc = open_iface(&mb.sim, specs[k].arg, specs[k].sim, false); rc != 0) return rc;
    if (specs[k].line.find('/') == std::string::npos) {
      if (const int rc = open_iface(&mb.line, specs[k].arg, specs[k].line, false); rc != 0) return rc;
      continue;
    }
    std::string why;
    mb.line.name = specs[k].line;
    mb.tty = open_raw_tty(specs[k].line.c_str(), vtime, &why);
    if (mb.tty < 0) {
      std::fprintf(stderr, "%s: --bus %s: %s: %s\n", kTool, specs[k].arg.c_str(), specs[k].line.c_str(), why.c_str());
      return 2;
    }
    // As slcand -o -c -s8 would: close, 1 Mbit/s, open (the board answers each with an empty line).
    static const char kOpen[] = "C\rS8\rO\r";
    if (!write_all(mb.tty, kOpen, sizeof kOpen - 1, timeout_ms)) {
      std::fprintf(stderr, "%s: --bus %s: %s: %s\n", kTool, specs[k].arg.c_str(), specs[k].line.c_str(),
                   std::strerror(errno));
      return 2;
    }
  }
  Iface host;
  if (const int rc = open_iface(&host, host_spec, host_spec.substr(host_name.size() + 1), true); rc != 0) return rc;

  // The control line, raw.
  Control control;
  control.path = args.control;
  {
    std::string why;
    control.fd = open_raw_tty(args.control, vtime, &why);
    if (control.fd < 0) {
      std::fprintf(stderr, "%s: --control %s: %s\n", kTool, args.control, why.c_str());
      return 2;
    }
  }

  const int clock_fd = static_cast<int>(args.clock_fd), ack_fd = static_cast<int>(args.ack_fd);
  if (fcntl(clock_fd, F_GETFD) < 0 || fcntl(ack_fd, F_GETFD) < 0) {
    std::fprintf(stderr, "%s: --clock/--ack: %s\n", kTool, std::strerror(errno));
    return 2;
  }
  FILE* csv = nullptr;
  if (args.csv != nullptr) {
    csv = std::fopen(args.csv, "w");
    if (csv == nullptr) {
      std::fprintf(stderr, "%s: --csv %s: %s\n", kTool, args.csv, std::strerror(errno));
      return 2;
    }
    csv_header(csv, m);
  }
  FILE* instr_out = nullptr;
  if (args.instructions != nullptr) {
    instr_out = std::fopen(args.instructions, "w");
    if (instr_out == nullptr) {
      std::fprintf(stderr, "%s: --instructions %s: %s\n", kTool, args.instructions, std::strerror(errno));
      return 2;
    }
  }
  if (!args.safety)
    std::fprintf(stderr, "%s: --safety off: the host's torques are relayed without the safety torque\n", kTool);

  bool failed = false;  // an E line, a malformed line, a frame that could not be forwarded
  uint64_t e_lines = 0, unknown_lines = 0, bad_rows = 0;
  std::string out = args.safety ? "M1\r" : "M0\r";  // the control line's next write
  std::vector<hycol_can_frame> frames;
  std::vector<uint64_t> instructions;
  std::string clock_in, line;
  std::size_t clock_scan = 0;
  uint64_t ticks = 0, now_us = 0;
  uint64_t last_state = 0, last_latched = 0, state = 0, latched = 0;
  bool board_tick_warned = false;

  // Handles one line from the board other than A and F: host frames queue on
  // host.out, R rows to --csv, E lines to stderr. Returns false for A/F.
  auto handle_line = [&](const std::string& l) -> bool {
    if (l.empty()) return true;  // the answer to a command
    switch (l[0]) {
      case 'A':
      case 'F':
        return false;
      case 'R': {
        const std::vector<std::string_view> v = split(std::string_view(l).substr(1));
        if (csv != nullptr && !csv_row(csv, m, v)) {
          if (bad_rows++ < 5) std::fprintf(stderr, "%s: a malformed R row: '%s'\n", kTool, l.c_str());
          failed = true;
        }
        return true;
      }
      case 'H':  // a hello from a (re)boot: the one the link waited for came first
        return true;
      case 'E':
        ++e_lines;
        failed = true;
        std::fprintf(stderr, "%s: the board: %s\n", kTool, l.c_str() + 1);
        return true;
      case 't':
      case 'T':
      case 'd':
      case 'D':
      case 'b':
      case 'B': {
        hycol_can_frame f{};
        if (hycol_slcan_decode(l.data(), static_cast<uint32_t>(l.size()), &f) == HYCOL_SLCAN_FRAME) {
          host.out.push_back(f);
          return true;
        }
        break;
      }
      default:
        break;
    }
    if (unknown_lines++ < 5) std::fprintf(stderr, "%s: a line out of the protocol from the board: '%s'\n", kTool, l.c_str());
    failed = true;
    return true;
  };
  // Reads the control line up to the next A or F line (in *line).
  auto read_until = [&](char letter) {
    const char* why = "";
    for (;;) {
      if (!control.next_line(&line, waits, &why))
        die("--control %s: no %c line from the board after tick %" PRIu64 " (t=%" PRIu64 " us): %s", control.path.c_str(),
            letter, ticks, now_us, why);
      if (!handle_line(line)) {
        if (line[0] == letter) return;
        if (unknown_lines++ < 5) std::fprintf(stderr, "%s: an unexpected line from the board: '%s'\n", kTool, line.c_str());
        failed = true;
      }
    }
  };

  // Hello: the board's H line, after its boot or on '?' (what it said before
  // the line was open is lost; what is read before the H is a previous
  // run's and is dropped). Every run starts from a fresh boot: the board
  // resets on the Q that ended the previous one.
  {
    bool hello = false;
    for (int attempt = 0; attempt < 12 && !hello; ++attempt) {
      if (!write_all(control.fd, "?\r", 2, timeout_ms))
        die("--control %s: write failed: %s", control.path.c_str(), std::strerror(errno));
      const char* why = "";
      while (!hello && control.next_line(&line, 1, &why)) hello = !line.empty() && line[0] == 'H';
    }
    if (!hello) die("--control %s: no hello (H line) from the board", control.path.c_str());
  }

  for (;;) {
    if (args.max_ticks != 0 && ticks >= args.max_ticks) break;
    // The clock's next line.
    std::size_t nl;
    bool eof = false;
    while ((nl = clock_in.find('\n', clock_scan)) == std::string::npos) {
      clock_scan = clock_in.size();
      char buf[256];
      const ssize_t n = read(clock_fd, buf, sizeof buf);
      if (n < 0 && errno == EINTR) continue;
      if (n < 0 && (errno == EAGAIN || errno == EWOULDBLOCK)) {
        pollfd p{clock_fd, POLLIN, 0};
        poll(&p, 1, -1);
        continue;
      }
      if (n <= 0) {
        eof = true;
        break;
      }
      clock_in.append(buf, static_cast<std::size_t>(n));
    }
    if (eof) break;
    std::string tline = clock_in.substr(0, nl);
    clock_in.erase(0, nl + 1);
    clock_scan = 0;
    if (!tline.empty() && tline.back() == '\r') tline.pop_back();
    uint64_t t = 0;
    if (!parse_u64(tline, &t) || t < now_us) {
      std::fprintf(stderr, "%s: --clock: line %" PRIu64 " '%s' is not a time in µs at or after %" PRIu64 "\n", kTool,
                   ticks + 1, tline.c_str(), now_us);
      return 2;
    }
    now_us = t;

    // Everything pending on the simulator's sides: motor frames to the lines
    // (counted), host frames to the control line, then the sync.
    {
      pollfd p[HYCOL_GW_MAX_BUSES + 1];
      nfds_t n = 0;
      for (MotorBus& mb : motors) p[n++] = pollfd{mb.sim.bus.fd, POLLIN, 0};
      p[n++] = pollfd{host.bus.fd, POLLIN, 0};
      if (poll(p, n, 0) > 0) {
        for (std::size_t k = 0; k < motors.size(); ++k) {
          if (p[k].revents == 0) continue;
          MotorBus& mb = motors[k];
          if (mb.sim.drain(&mb.line.out) < 0) die("--bus %s: %s: read failed: %s", mb.bus_name.c_str(), mb.sim.name.c_str(), std::strerror(errno));
        }
        if (p[motors.size()].revents != 0) {
          frames.clear();
          if (host.drain(&frames) < 0) die("--bus %s: %s: read failed: %s", host_name.c_str(), host.name.c_str(), std::strerror(errno));
          for (const hycol_can_frame& f : frames) {
            char buf[HYCOL_SLCAN_MAX_LINE];
            const int32_t len = hycol_slcan_encode(&f, buf, sizeof buf);
            if (len > 0) out.append(buf, static_cast<std::size_t>(len));
          }
        }
      }
      for (MotorBus& mb : motors) {
        mb.to_line_since_sync += mb.line.out.size();
        mb.to_line_total += mb.line.out.size();
        if (!mb.line_flush(timeout_ms)) die("--bus %s: the line %s takes no more frames", mb.bus_name.c_str(), mb.line.name.c_str());
      }
    }
    char sync[96];
    int len = std::snprintf(sync, sizeof sync, "Y%" PRIu64, now_us);
    for (MotorBus& mb : motors) {
      len += std::snprintf(sync + len, sizeof sync - static_cast<std::size_t>(len), ",%" PRIu64, mb.to_line_since_sync);
      mb.to_line_since_sync = 0;
    }
    out.append(sync, static_cast<std::size_t>(len));
    out.push_back('\r');
    if (!write_all(control.fd, out.data(), out.size(), timeout_ms))
      die("--control %s: write failed at tick %" PRIu64 ": %s", control.path.c_str(), ticks + 1, std::strerror(errno));
    out.clear();

    // The board's lines up to the tick's A.
    read_until('A');
    ++ticks;
    {
      const std::vector<std::string_view> v = split(std::string_view(line).substr(1));
      uint64_t board_tick = 0, instr = 0;
      bool ok = v.size() == 4 + motors.size() && parse_u64(v[0], &board_tick) && parse_u64(v[1], &state) && state <= 3 &&
                parse_u64(v[2], &latched, 16) && parse_u64(v.back(), &instr);
      for (std::size_t k = 0; ok && k < motors.size(); ++k) {
        uint64_t mk = 0;
        ok = parse_u64(v[3 + k], &mk);
        motors[k].expected += mk;
      }
      if (!ok) die("--control %s: a malformed A line at tick %" PRIu64 ": '%s'", control.path.c_str(), ticks, line.c_str());
      if (board_tick != ticks && !board_tick_warned) {
        std::fprintf(stderr, "%s: the board counts tick %" PRIu64 " where the link counts %" PRIu64 "\n", kTool,
                     board_tick, ticks);
        board_tick_warned = true;
      }
      instructions.push_back(instr);
      if (instr_out != nullptr) std::fprintf(instr_out, "%" PRIu64 "\n", instr);
    }
    // The tick's host frames, then its motor frames, to the simulator.
    if (!host.flush(timeout_ms)) die("--bus %s: %s takes no more frames", host_name.c_str(), host.name.c_str());
    for (MotorBus& mb : motors) {
      uint64_t deadline = 0;  // socket lines: read the clock only when waiting
      int idle = 0;           // tty lines: reads that timed out in a row
      while (mb.received < mb.expected) {
        const int n = mb.line_drain(&mb.sim.out);
        if (n == -1) die("--bus %s: %s: read failed: %s", mb.bus_name.c_str(), mb.line.name.c_str(), std::strerror(errno));
        if (n >= 0) mb.received += static_cast<uint64_t>(n);
        if (mb.received >= mb.expected) break;
        bool late = false;
        if (mb.tty >= 0) {
          idle = n == -2 ? idle + 1 : 0;
          late = idle >= waits;
        } else {
          const uint64_t now = monotonic_ms();
          if (deadline == 0) deadline = now + static_cast<uint64_t>(timeout_ms);
          late = now >= deadline;
          pollfd p{mb.line_fd(), POLLIN, 0};
          if (!late) poll(&p, 1, static_cast<int>(deadline - now));
        }
        if (late)
          die("--bus %s: %" PRIu64 " of the board's frames did not arrive on %s within %d s (tick %" PRIu64
              ", t=%" PRIu64 " us)",
              mb.bus_name.c_str(), mb.expected - mb.received, mb.line.name.c_str(), timeout_ms / 1000, ticks, now_us);
      }
      if (mb.received > mb.expected)
        die("--bus %s: %" PRIu64 " frames more on %s than the board wrote (tick %" PRIu64 ")", mb.bus_name.c_str(),
            mb.received - mb.expected, mb.line.name.c_str(), ticks);
      if (!mb.sim.flush(timeout_ms)) die("--bus %s: %s takes no more frames", mb.bus_name.c_str(), mb.sim.name.c_str());
    }
    if (!args.quiet && (state != last_state || latched != last_latched)) {
      std::fprintf(stderr, "t=%" PRIu64 " us tick %" PRIu64 ": %s faults 0x%03x", now_us, ticks, state_name(state),
                   static_cast<unsigned>(latched));
      for (uint32_t k = 0; k < kFaultKinds; ++k)
        if ((latched & (1u << k)) != 0u) std::fprintf(stderr, " %s", kFaultNames[k]);
      std::fprintf(stderr, "\n");
      last_state = state;
      last_latched = latched;
    }
    char ack[96];
    const int alen = std::snprintf(ack, sizeof ack, "%" PRIu64 " %s 0x%03x\n", ticks, state_name(state),
                                   static_cast<unsigned>(latched));
    if (!write_all(ack_fd, ack, static_cast<std::size_t>(alen), -1))
      die("--ack: write failed at tick %" PRIu64 ": %s", ticks, std::strerror(errno));
  }

  // The end: Q, the board's counters.
  out.append("Q\r");
  if (!write_all(control.fd, out.data(), out.size(), timeout_ms))
    die("--control %s: write failed at the end: %s", control.path.c_str(), std::strerror(errno));
  read_until('F');
  const std::vector<std::string_view> f = split(std::string_view(line).substr(1));
  uint64_t fv[7 + kFaultKinds + 1] = {0};
  bool ok = f.size() == sizeof fv / sizeof fv[0];
  for (std::size_t k = 0; ok && k < f.size(); ++k) ok = parse_u64(f[k], &fv[k], k == 2 ? 16 : 10) && (k != 1 || fv[k] <= 3);
  if (!ok) die("--control %s: a malformed F line: '%s'", control.path.c_str(), line.c_str());
  const uint64_t board_errors = fv[7 + kFaultKinds];
  if (fv[0] != ticks)
    std::fprintf(stderr, "%s: the board ran %" PRIu64 " ticks, the link synced %" PRIu64 "\n", kTool, fv[0], ticks);
  std::printf("qemu-link %s: %" PRIu64 " ticks, state %s, faults latched 0x%03x\n", model->name, fv[0],
              state_name(fv[1]), static_cast<unsigned>(fv[2]));
  std::printf("frames sent %" PRIu64 " received %" PRIu64 " dropped %" PRIu64 "; deadline misses (loop) %" PRIu64 "\n",
              fv[3], fv[4], fv[5], fv[6]);
  std::printf("fault counts:");
  for (std::size_t k = 0; k < kFaultKinds; ++k) std::printf(" %s=%" PRIu64, kFaultNames[k], fv[7 + k]);
  std::printf("\n");
  for (MotorBus& mb : motors) {
    std::printf("bus %s: error frames %u (%s), %u (%s)", mb.bus_name.c_str(), static_cast<unsigned>(mb.sim.bus.error_frames),
                mb.sim.name.c_str(), static_cast<unsigned>(mb.line.bus.error_frames), mb.line.name.c_str());
    if (mb.tty >= 0) {
      std::printf(", lines not a frame %u", static_cast<unsigned>(mb.tty_bad));
      failed = failed || mb.tty_bad != 0;
      close(mb.tty);
    }
    std::printf("; frames to the line %" PRIu64 ", from it %" PRIu64 "\n", mb.to_line_total, mb.received);
    socketcan_close(&mb.sim.bus);
    socketcan_close(&mb.line.bus);
  }
  std::printf("bus %s: error frames %u (%s)\n", host_name.c_str(), static_cast<unsigned>(host.bus.error_frames),
              host.name.c_str());
  socketcan_close(&host.bus);
  std::printf("board errors %" PRIu64 ", E lines %" PRIu64 ", lines out of the protocol %" PRIu64 "\n", board_errors,
              e_lines, unknown_lines + bad_rows);
  std::vector<uint64_t> sorted = instructions;
  std::sort(sorted.begin(), sorted.end());
  std::printf("instructions per tick: p50 %" PRIu64 ", p99 %" PRIu64 ", max %" PRIu64 " (%zu ticks)\n",
              percentile(sorted, 0.5), percentile(sorted, 0.99), sorted.empty() ? 0 : sorted.back(), sorted.size());
  close(control.fd);
  if (csv != nullptr && (std::ferror(csv) != 0 || std::fclose(csv) != 0)) {
    std::fprintf(stderr, "%s: --csv %s: write failed\n", kTool, args.csv);
    failed = true;
  }
  if (instr_out != nullptr && (std::ferror(instr_out) != 0 || std::fclose(instr_out) != 0)) {
    std::fprintf(stderr, "%s: --instructions %s: write failed\n", kTool, args.instructions);
    failed = true;
  }
  if (board_errors > 0) std::fprintf(stderr, "%s: the board counted %" PRIu64 " errors\n", kTool, board_errors);
  return failed || board_errors > 0 ? 1 : 0;
}
