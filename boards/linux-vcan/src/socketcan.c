#define _DEFAULT_SOURCE /* ifreq, IFNAMSIZ */
#include "linux_vcan/socketcan.h"

#include <errno.h>
#include <fcntl.h>
#include <linux/can/error.h>
#include <linux/can/raw.h>
#include <net/if.h>
#include <string.h>
#include <sys/ioctl.h>
#include <sys/socket.h>
#include <unistd.h>

#include "hycol/loop/board.h"

int32_t socketcan_to_kernel(const hycol_can_frame* in, struct canfd_frame* out, uint32_t* size) {
  memset(out, 0, sizeof *out);
  const bool extended = (in->flags & HYCOL_CAN_EXTENDED) != 0u;
  if (in->id > (extended ? CAN_EFF_MASK : CAN_SFF_MASK)) return SOCKETCAN_ERR_FRAME;
  out->can_id = in->id | (extended ? CAN_EFF_FLAG : 0u);
  if ((in->flags & HYCOL_CAN_FD) != 0u) {
    if (!hycol_can_fd_len_ok(in->len)) return SOCKETCAN_ERR_FRAME;
    out->len = in->len;
    out->flags = (uint8_t)(CANFD_FDF | ((in->flags & HYCOL_CAN_BRS) != 0u ? CANFD_BRS : 0u));
    *size = CANFD_MTU;
  } else {
    if (in->len > CAN_MAX_DLEN) return SOCKETCAN_ERR_FRAME;
    out->len = in->len;
    *size = CAN_MTU;
  }
  memcpy(out->data, in->data, in->len);
  return 0;
}

int32_t socketcan_from_kernel(const struct canfd_frame* in, uint32_t size, hycol_can_frame* out) {
  if ((in->can_id & CAN_ERR_FLAG) != 0u) return SOCKETCAN_ERR_BUS;
  if ((in->can_id & CAN_RTR_FLAG) != 0u) return SOCKETCAN_ERR_FRAME; /* no protocol here uses remote frames */
  const bool fd = size == CANFD_MTU;
  if (size != CAN_MTU && size != CANFD_MTU) return SOCKETCAN_ERR_FRAME;
  if (fd ? !hycol_can_fd_len_ok(in->len) : in->len > CAN_MAX_DLEN) return SOCKETCAN_ERR_FRAME;
  const bool extended = (in->can_id & CAN_EFF_FLAG) != 0u;
  out->id = in->can_id & (extended ? CAN_EFF_MASK : CAN_SFF_MASK);
  out->len = in->len;
  out->flags = (uint8_t)((extended ? HYCOL_CAN_EXTENDED : 0u) | (fd ? HYCOL_CAN_FD : 0u) |
                         (fd && (in->flags & CANFD_BRS) != 0u ? HYCOL_CAN_BRS : 0u));
  out->reserved[0] = out->reserved[1] = 0u;
  memcpy(out->data, in->data, in->len);
  return 1;
}

int32_t socketcan_open(socketcan_bus* bus, const char* name) {
  memset(bus, 0, sizeof *bus);
  bus->fd = -1;
  if (name == NULL || strlen(name) >= IFNAMSIZ) return SOCKETCAN_ERR_INTERFACE;
  const int fd = socket(PF_CAN, SOCK_RAW, CAN_RAW);
  if (fd < 0) return SOCKETCAN_ERR_SOCKET;
  struct ifreq ifr;
  memset(&ifr, 0, sizeof ifr);
  strncpy(ifr.ifr_name, name, IFNAMSIZ - 1);
  if (ioctl(fd, SIOCGIFINDEX, &ifr) < 0) {
    close(fd);
    return SOCKETCAN_ERR_INTERFACE;
  }
  const int index = ifr.ifr_ifindex;
  if (ioctl(fd, SIOCGIFMTU, &ifr) < 0) {
    close(fd);
    return SOCKETCAN_ERR_INTERFACE;
  }
  bus->fd_frames = ifr.ifr_mtu == CANFD_MTU;
  const int on = 1;
  const can_err_mask_t errors = CAN_ERR_MASK;
  if ((bus->fd_frames && setsockopt(fd, SOL_CAN_RAW, CAN_RAW_FD_FRAMES, &on, sizeof on) < 0) ||
      setsockopt(fd, SOL_CAN_RAW, CAN_RAW_ERR_FILTER, &errors, sizeof errors) < 0) {
    close(fd);
    return SOCKETCAN_ERR_SOCKET;
  }
  struct sockaddr_can addr;
  memset(&addr, 0, sizeof addr);
  addr.can_family = AF_CAN;
  addr.can_ifindex = index;
  if (bind(fd, (struct sockaddr*)&addr, sizeof addr) < 0 || fcntl(fd, F_SETFL, fcntl(fd, F_GETFL) | O_NONBLOCK) < 0) {
    close(fd);
    return SOCKETCAN_ERR_SOCKET;
  }
  bus->fd = fd;
  return 0;
}

void socketcan_close(socketcan_bus* bus) {
  if (bus->fd >= 0) close(bus->fd);
  bus->fd = -1;
}

int32_t socketcan_send(socketcan_bus* bus, const hycol_can_frame* frame) {
  struct canfd_frame k;
  uint32_t size = 0;
  const int32_t rc = socketcan_to_kernel(frame, &k, &size);
  if (rc != 0) return rc;
  if (size == CANFD_MTU && !bus->fd_frames) return SOCKETCAN_ERR_FRAME; /* an FD frame on a classic interface */
  const ssize_t n = write(bus->fd, &k, size);
  if (n == (ssize_t)size) return 0;
  if (n < 0 && (errno == EAGAIN || errno == EWOULDBLOCK || errno == ENOBUFS)) return HYCOL_BOARD_BUSY;
  return SOCKETCAN_ERR_BUS;
}

int32_t socketcan_receive(socketcan_bus* bus, hycol_can_frame* frame) {
  struct canfd_frame k;
  const ssize_t n = read(bus->fd, &k, sizeof k);
  if (n < 0) return errno == EAGAIN || errno == EWOULDBLOCK ? 0 : SOCKETCAN_ERR_BUS;
  const int32_t rc = socketcan_from_kernel(&k, (uint32_t)n, frame);
  if (rc == SOCKETCAN_ERR_BUS) {
    ++bus->error_frames;
    bus->last_error_id = k.can_id;
  }
  return rc;
}
