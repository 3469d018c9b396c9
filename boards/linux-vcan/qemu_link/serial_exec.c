/* hycol-serial-exec: runs a command with unix-socket connections on file
 * descriptors 3, 4, 5, ...: QEMU's UARTs (unix-socket chardevs) handed to
 * user-mode Linux as serial lines (ssl0=fd:3 ...), docs/qemu-slcan.md.
 *
 *   hycol-serial-exec SOCKET_PATH... -- COMMAND [ARG...]
 *
 * Connects to each socket in order (retrying for up to 10 s while QEMU
 * creates them), places the n-th connection on fd 3+n-1 (without
 * close-on-exec) and execs COMMAND (PATH searched).
 * Exit: 2 for bad arguments, 1 when a socket cannot be connected or COMMAND
 * cannot be run (one line naming it); else COMMAND's. */
#define _GNU_SOURCE
#include <errno.h>
#include <fcntl.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/socket.h>
#include <sys/un.h>
#include <time.h>
#include <unistd.h>

#define MAX_SOCKETS 16
#define RETRY_MS 10000

static int usage(const char* why) {
  fprintf(stderr, "hycol-serial-exec: %s\nusage: hycol-serial-exec SOCKET_PATH... -- COMMAND [ARG...]\n", why);
  return 2;
}

static long long monotonic_ms(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (long long)ts.tv_sec * 1000 + ts.tv_nsec / 1000000;
}

/* A connected socket's fd, or -1 (errno) after RETRY_MS of refusals. */
static int connect_retrying(const char* path) {
  struct sockaddr_un addr;
  memset(&addr, 0, sizeof addr);
  addr.sun_family = AF_UNIX;
  memcpy(addr.sun_path, path, strlen(path) + 1);
  const long long deadline = monotonic_ms() + RETRY_MS;
  for (;;) {
    const int fd = socket(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0);
    if (fd < 0) return -1;
    if (connect(fd, (const struct sockaddr*)&addr, sizeof addr) == 0) return fd;
    const int e = errno;
    close(fd);
    errno = e;
    if ((e != ENOENT && e != ECONNREFUSED && e != EAGAIN) || monotonic_ms() >= deadline) return -1;
    const struct timespec pause = {0, 50 * 1000 * 1000};
    nanosleep(&pause, NULL);
  }
}

int main(int argc, char** argv) {
  int sep = -1;
  for (int i = 1; i < argc; ++i)
    if (strcmp(argv[i], "--") == 0) {
      sep = i;
      break;
    }
  if (sep < 0) return usage("no '--' before the command");
  const int sockets = sep - 1;
  if (sockets == 0) return usage("no socket path");
  if (sockets > MAX_SOCKETS) return usage("too many sockets (at most 16)");
  if (sep + 1 >= argc) return usage("no command after '--'");
  struct sockaddr_un probe;
  for (int i = 1; i < sep; ++i) {
    if (argv[i][0] == '\0' || strlen(argv[i]) >= sizeof probe.sun_path) {
      char why[160];
      snprintf(why, sizeof why, "'%.100s': not a unix socket path (1..%zu characters)", argv[i],
               sizeof probe.sun_path - 1);
      return usage(why);
    }
  }
  /* Connect all, each moved above the target range (3 .. 3+sockets-1) so
   * that placing one never closes another. */
  int high[MAX_SOCKETS];
  for (int i = 0; i < sockets; ++i) {
    const int fd = connect_retrying(argv[1 + i]);
    if (fd < 0) {
      fprintf(stderr, "hycol-serial-exec: %s: cannot connect: %s\n", argv[1 + i], strerror(errno));
      return 1;
    }
    high[i] = fcntl(fd, F_DUPFD_CLOEXEC, 3 + sockets);
    if (high[i] < 0) {
      fprintf(stderr, "hycol-serial-exec: %s: %s\n", argv[1 + i], strerror(errno));
      return 1;
    }
    close(fd);
  }
  for (int i = 0; i < sockets; ++i) {
    if (dup2(high[i], 3 + i) < 0) { /* dup2 clears close-on-exec on the copy */
      fprintf(stderr, "hycol-serial-exec: %s: dup2: %s\n", argv[1 + i], strerror(errno));
      return 1;
    }
    close(high[i]);
  }
  execvp(argv[sep + 1], argv + sep + 1);
  fprintf(stderr, "hycol-serial-exec: %s: %s\n", argv[sep + 1], strerror(errno));
  return 1;
}
