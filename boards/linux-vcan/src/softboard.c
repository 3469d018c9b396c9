/* hycol-softboard: the gateway firmware (firmware/loop) on Linux SocketCAN,
 * the simulated board of docs/softboard.md.
 *
 *   hycol-softboard --model NAME --bus BUS=IFACE... [--clock real|FD] [--ticks N]
 *                   [--ack FD] [--fifo PRIORITY] [--safety on|off] [--csv FILE] [--quiet]
 *
 * --model   a generated robot with a gateway configuration (generated/NAME)
 * --bus     every bus of its configuration (can0, can1, host, ...) on a
 *           SocketCAN interface (vcan0, can0, ...)
 * --clock   real: a 10 kHz clock_nanosleep(TIMER_ABSTIME) loop on
 *           CLOCK_MONOTONIC, period jitter printed at exit; FD: simulated
 *           time, one tick per line read from file descriptor FD (the tick's
 *           time in µs, decimal), the run ends at end of file
 * --ack     with a simulated clock: a line "TICK STATE FAULTS" written to
 *           FD after each tick (the simulator waits for it)
 * --ticks   stop after N ticks (default: until SIGINT/SIGTERM or the clock ends)
 * --fifo    SCHED_FIFO at PRIORITY and mlockall (root)
 * --safety  off: relay without the safety torque, for the comparison runs
 *           (the collision the layer prevents; the default is on)
 * --csv     a row per millisecond of the tick clock (the first tick at or
 *           after each ms): t_us, the gateway's state, the safety torque
 *           added to every joint's command (N·m, 0 with --safety off), the
 *           model's active pairs and its closest capsule pair (m) and
 *           joint-space pair (rad) with their names (empty while the model
 *           has not run that tick)
 *
 * Exit: 0 after a clean run, 2 for bad arguments or an interface that cannot
 * be opened (one line naming it), 1 when the gateway refuses its
 * configuration or the --csv file could not be written. State changes and latched faults go to stderr as they
 * happen; the counters to stdout at the end. */
#define _GNU_SOURCE
#include <errno.h>
#include <inttypes.h>
#include <sched.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/mman.h>
#include <time.h>
#include <unistd.h>

#include "hycol/loop/gateway.h"
#include "linux_vcan/socketcan.h"
#include "softboard_models.h"

typedef struct {
  socketcan_bus bus[HYCOL_GW_MAX_BUSES];
  uint64_t now_us;
  bool led;
  uint32_t kicks;
} softboard;

static int32_t board_send(void* c, uint8_t bus, const hycol_can_frame* f) {
  return socketcan_send(&((softboard*)c)->bus[bus], f);
}
static int32_t board_receive(void* c, uint8_t bus, hycol_can_frame* f) {
  return socketcan_receive(&((softboard*)c)->bus[bus], f);
}
static uint64_t board_now(void* c) { return ((softboard*)c)->now_us; }
static void board_kick(void* c) { ++((softboard*)c)->kicks; }
static void board_led(void* c, bool on) { ((softboard*)c)->led = on; }

static volatile sig_atomic_t stop_requested = 0;
static void on_signal(int sig) {
  (void)sig;
  stop_requested = 1;
}

static const char* state_name(hycol_gw_state s) {
  switch (s) {
    case HYCOL_GW_BOOT: return "BOOT";
    case HYCOL_GW_WAIT_DRIVERS: return "WAIT_DRIVERS";
    case HYCOL_GW_ARMED: return "ARMED";
    case HYCOL_GW_SAFE: return "SAFE";
    default: return "?";
  }
}

static const char* const kFaultNames[HYCOL_GW_FAULT_KINDS] = {
    "tables", "host_timeout", "host_invalid", "reply_timeout", "reply_invalid", "driver", "model", "send", "receive"};

static int usage(const char* why) {
  fprintf(stderr, "hycol-softboard: %s\n", why);
  fprintf(stderr,
          "usage: hycol-softboard --model NAME --bus BUS=IFACE... [--clock real|FD] [--ticks N] [--ack FD] "
          "[--fifo PRIORITY] [--safety on|off] [--csv FILE] [--quiet]\nmodels:");
  for (size_t i = 0; i < softboard_model_count; ++i) fprintf(stderr, " %s", softboard_models[i].name);
  fprintf(stderr, "\n");
  return 2;
}

static bool parse_u64(const char* s, uint64_t* out) {
  if (s == NULL || *s == '\0') return false;
  char* end = NULL;
  errno = 0;
  const unsigned long long v = strtoull(s, &end, 10);
  if (errno != 0 || end == NULL || *end != '\0' || s[0] == '-') return false;
  *out = (uint64_t)v;
  return true;
}

/* --csv: the header, then a row per millisecond. The closest pair of each
 * class is searched here, on the PC, over the model's data of the tick (the
 * gateway's telemetry spreads that search over ticks). */
static void csv_header(FILE* f, const hycol_model_f32* m) {
  fprintf(f, "t_us,state");
  for (uint32_t j = 0; j < m->joint_count; ++j) fprintf(f, ",tau_safety_%s", m->joint_names[j]);
  fprintf(f, ",active_pairs,capsule_min_m,capsule_pair,joint_space_min_rad,joint_space_pair\n");
}

static void csv_closest(FILE* f, const hycol_gateway* gw, uint32_t first, uint32_t count) {
  uint32_t at = first;
  for (uint32_t k = first + 1u; k < first + count; ++k)
    if (gw->data.distance[k] < gw->data.distance[at]) at = k;
  if (gw->model_evaluated && count > 0u)
    fprintf(f, ",%.6f,%s", (double)gw->data.distance[at], gw->model->pair_names[at]);
  else
    fprintf(f, ",,");
}

static void csv_row(FILE* f, const hycol_gateway* gw, uint64_t now_us) {
  const hycol_model_f32* m = gw->model;
  fprintf(f, "%" PRIu64 ",%s", now_us, state_name(gw->state));
  /* As command_for sends it: none on a joint whose state is lost. */
  for (uint32_t j = 0; j < m->joint_count; ++j)
    fprintf(f, ",%.6f", gw->state_ok[j] ? (double)gw->tau_safety[j] : 0.0);
  if (gw->model_evaluated)
    fprintf(f, ",%u", (unsigned)gw->data.active_count);
  else
    fprintf(f, ",");
  csv_closest(f, gw, 0u, m->capsule_pair_count);
  csv_closest(f, gw, m->capsule_pair_count, m->joint_space_pair_count);
  fprintf(f, "\n");
}

/* Lateness histogram of the real-time clock: 1 µs bins up to 100 ms. */
#define LATE_BINS 100000u
static uint32_t late_histogram[LATE_BINS + 1u];

static uint64_t late_percentile(uint64_t count, double p) {
  const uint64_t want = (uint64_t)(p * (double)count);
  uint64_t seen = 0;
  for (uint32_t i = 0; i <= LATE_BINS; ++i) {
    seen += late_histogram[i];
    if (seen > want) return i;
  }
  return LATE_BINS;
}

static uint64_t monotonic_ns(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (uint64_t)ts.tv_sec * 1000000000u + (uint64_t)ts.tv_nsec;
}

int main(int argc, char** argv) {
  const char* model_name = NULL;
  const char* bus_arg[HYCOL_GW_MAX_BUSES * 2];
  size_t bus_args = 0;
  const char* clock_arg = "real";
  const char* csv_path = NULL;
  uint64_t max_ticks = 0, ack_fd = 0, fifo = 0;
  bool ack = false, quiet = false, safety = true;
  for (int i = 1; i < argc; ++i) {
    const char* a = argv[i];
    const char* v = i + 1 < argc ? argv[i + 1] : NULL;
    if (strcmp(a, "--model") == 0 && v) {
      model_name = v;
      ++i;
    } else if (strcmp(a, "--bus") == 0 && v) {
      if (bus_args == sizeof bus_arg / sizeof bus_arg[0]) return usage("--bus: too many");
      bus_arg[bus_args++] = v;
      ++i;
    } else if (strcmp(a, "--clock") == 0 && v) {
      clock_arg = v;
      ++i;
    } else if (strcmp(a, "--ticks") == 0 && v) {
      if (!parse_u64(v, &max_ticks) || max_ticks == 0) return usage("--ticks: a positive integer");
      ++i;
    } else if (strcmp(a, "--ack") == 0 && v) {
      if (!parse_u64(v, &ack_fd) || ack_fd > 1024) return usage("--ack: a file descriptor");
      ack = true;
      ++i;
    } else if (strcmp(a, "--fifo") == 0 && v) {
      if (!parse_u64(v, &fifo) || fifo < 1 || fifo > 99) return usage("--fifo: a priority 1..99");
      ++i;
    } else if (strcmp(a, "--safety") == 0 && v) {
      if (strcmp(v, "on") != 0 && strcmp(v, "off") != 0) return usage("--safety: on or off");
      safety = strcmp(v, "on") == 0;
      ++i;
    } else if (strcmp(a, "--csv") == 0 && v) {
      if (*v == '\0') return usage("--csv: a file name");
      csv_path = v;
      ++i;
    } else if (strcmp(a, "--quiet") == 0) {
      quiet = true;
    } else {
      char why[128];
      snprintf(why, sizeof why, "unknown or incomplete argument '%s'", a);
      return usage(why);
    }
  }
  if (model_name == NULL) return usage("--model is required");
  const softboard_model* model = softboard_find_model(model_name);
  if (model == NULL) {
    char why[160];
    snprintf(why, sizeof why, "--model: no generated gateway configuration '%s'", model_name);
    return usage(why);
  }
  const hycol_gw_config* config = model->config;
  uint64_t clock_fd = 0;
  const bool real_time = strcmp(clock_arg, "real") == 0;
  if (!real_time && !parse_u64(clock_arg, &clock_fd)) return usage("--clock: 'real' or a file descriptor");
  if (ack && real_time) return usage("--ack needs a simulated clock (--clock FD)");
  FILE* csv = NULL;
  if (csv_path != NULL) {
    csv = fopen(csv_path, "w");
    if (csv == NULL) {
      fprintf(stderr, "hycol-softboard: --csv %s: %s\n", csv_path, strerror(errno));
      return 2;
    }
    csv_header(csv, model->model);
  }

  static softboard sb;
  for (uint32_t b = 0; b < HYCOL_GW_MAX_BUSES; ++b) sb.bus[b].fd = -1;
  for (uint32_t b = 0; b < config->bus_count; ++b) {
    const char* iface = NULL;
    const size_t len = strlen(config->buses[b].name);
    for (size_t k = 0; k < bus_args; ++k)
      if (strncmp(bus_arg[k], config->buses[b].name, len) == 0 && bus_arg[k][len] == '=') iface = bus_arg[k] + len + 1;
    if (iface == NULL) {
      fprintf(stderr, "hycol-softboard: --bus: the configuration's bus '%s' has no interface (give --bus %s=IFACE)\n",
              config->buses[b].name, config->buses[b].name);
      return 2;
    }
    const int32_t rc = socketcan_open(&sb.bus[b], iface);
    if (rc != 0) {
      fprintf(stderr, "hycol-softboard: --bus %s=%s: %s%s%s\n", config->buses[b].name, iface,
              rc == SOCKETCAN_ERR_INTERFACE ? "no such CAN interface" : "cannot open a CAN_RAW socket",
              errno != 0 ? ": " : "", errno != 0 ? strerror(errno) : "");
      return 2;
    }
    if (config->buses[b].fd && !sb.bus[b].fd_frames) {
      fprintf(stderr, "hycol-softboard: --bus %s=%s: the bus is CAN FD, the interface's MTU is not (ip link set %s mtu 72)\n",
              config->buses[b].name, iface, iface);
      return 2;
    }
  }
  static hycol_gateway gw;
  const int32_t init = hycol_gw_init(&gw, config, model->model);
  if (init != 0) {
    fprintf(stderr, "hycol-softboard: the gateway refuses the configuration of %s (%d)\n", model->name, (int)init);
    return 1;
  }
  hycol_gw_set_safety_torque(&gw, safety);
  if (!safety) fprintf(stderr, "hycol-softboard: --safety off: the host's torques are relayed without the safety torque\n");
  if (fifo != 0) {
    struct sched_param sp;
    memset(&sp, 0, sizeof sp);
    sp.sched_priority = (int)fifo;
    if (sched_setscheduler(0, SCHED_FIFO, &sp) != 0 || mlockall(MCL_CURRENT | MCL_FUTURE) != 0) {
      fprintf(stderr, "hycol-softboard: --fifo %u: %s\n", (unsigned)fifo, strerror(errno));
      return 2;
    }
  }
  signal(SIGINT, on_signal);
  signal(SIGTERM, on_signal);
  FILE* clock_in = real_time ? NULL : fdopen((int)clock_fd, "r");
  FILE* ack_out = ack ? fdopen((int)ack_fd, "w") : NULL;
  if ((!real_time && clock_in == NULL) || (ack && ack_out == NULL)) {
    fprintf(stderr, "hycol-softboard: --clock/--ack: %s\n", strerror(errno));
    return 2;
  }
  const hycol_board board = {&sb, board_send, board_receive, board_now, board_kick, board_led};

  const uint64_t period_ns = (uint64_t)config->tick_us * 1000u, start_ns = monotonic_ns();
  uint64_t next_ns = start_ns, ticks = 0, late_max_ns = 0, missed = 0;
  hycol_gw_state last_state = gw.state;
  uint32_t last_latched = 0;
  uint64_t next_row_us = 0; /* --csv: the next row at the first tick at or after this time */
  char line[64];
  while (!stop_requested && (max_ticks == 0 || ticks < max_ticks)) {
    if (real_time) {
      next_ns += period_ns;
      const struct timespec ts = {(time_t)(next_ns / 1000000000u), (long)(next_ns % 1000000000u)};
      while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, NULL) == EINTR && !stop_requested) {
      }
      const uint64_t woke = monotonic_ns();
      const uint64_t late = woke > next_ns ? woke - next_ns : 0u;
      late_max_ns = late > late_max_ns ? late : late_max_ns;
      ++late_histogram[late / 1000u < LATE_BINS ? late / 1000u : LATE_BINS];
      if (late > period_ns) {
        ++missed;
        next_ns = woke; /* no burst of catch-up ticks */
      }
      sb.now_us = (woke - start_ns) / 1000u;
    } else {
      if (fgets(line, sizeof line, clock_in) == NULL) break;
      uint64_t t = 0;
      line[strcspn(line, "\r\n")] = '\0';
      if (!parse_u64(line, &t) || t < sb.now_us) {
        fprintf(stderr, "hycol-softboard: --clock: line %" PRIu64 " '%s' is not a time in µs at or after %" PRIu64 "\n",
                ticks + 1, line, sb.now_us);
        return 2;
      }
      sb.now_us = t;
    }
    hycol_gw_tick(&gw, &board);
    ++ticks;
    if (csv != NULL && sb.now_us >= next_row_us) {
      csv_row(csv, &gw, sb.now_us);
      next_row_us = (sb.now_us / 1000u + 1u) * 1000u;
    }
    if (!quiet && (gw.state != last_state || gw.latched != last_latched)) {
      fprintf(stderr, "t=%" PRIu64 " us tick %" PRIu64 ": %s faults 0x%03x", sb.now_us, ticks, state_name(gw.state),
              (unsigned)gw.latched);
      for (uint32_t k = 0; k < HYCOL_GW_FAULT_KINDS; ++k)
        if ((gw.latched & (1u << k)) != 0u) fprintf(stderr, " %s", kFaultNames[k]);
      fprintf(stderr, "\n");
      last_state = gw.state;
      last_latched = gw.latched;
    }
    if (ack_out != NULL) {
      fprintf(ack_out, "%" PRIu64 " %s 0x%03x\n", ticks, state_name(gw.state), (unsigned)gw.latched);
      fflush(ack_out);
    }
  }
  printf("softboard %s: %" PRIu64 " ticks, state %s, faults latched 0x%03x\n", model->name, ticks,
         state_name(gw.state), (unsigned)gw.latched);
  printf("frames sent %u received %u dropped %u; deadline misses (loop) %u\n", (unsigned)gw.frames_sent,
         (unsigned)gw.frames_received, (unsigned)gw.frames_dropped, (unsigned)gw.deadline_misses);
  printf("fault counts:");
  for (uint32_t k = 0; k < HYCOL_GW_FAULT_KINDS; ++k) printf(" %s=%u", kFaultNames[k], (unsigned)gw.fault_count[k]);
  printf("\n");
  for (uint32_t b = 0; b < config->bus_count; ++b) {
    printf("bus %s: error frames %u", config->buses[b].name, (unsigned)sb.bus[b].error_frames);
    if (sb.bus[b].error_frames != 0u) printf(" (last can_id 0x%08x)", (unsigned)sb.bus[b].last_error_id);
    printf("\n");
    socketcan_close(&sb.bus[b]);
  }
  if (csv != NULL && (ferror(csv) != 0 || fclose(csv) != 0)) {
    fprintf(stderr, "hycol-softboard: --csv %s: write failed\n", csv_path);
    return 1;
  }
  if (real_time && ticks > 0)
    printf("period jitter (wake-up lateness): p50 %" PRIu64 " us, p99 %" PRIu64 " us, max %" PRIu64
           " us; %" PRIu64 " ticks later than a period\n",
           late_percentile(ticks, 0.5), late_percentile(ticks, 0.99), late_max_ns / 1000u, missed);
  return 0;
}
