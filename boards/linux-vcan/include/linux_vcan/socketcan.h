/* SocketCAN under the gateway: one CAN_RAW socket per bus (CAN FD frames
 * enabled, error frames delivered, non-blocking), and the conversions
 * between the kernel's frames and hycol_can_frame. Linux only: this is the
 * soft-board's board layer, the portable loop never sees it. */
#ifndef LINUX_VCAN_SOCKETCAN_H
#define LINUX_VCAN_SOCKETCAN_H

#include <linux/can.h>
#include <stdbool.h>
#include <stdint.h>

#include "hycol/can/frame.h"

/* Named errors, negative like the board interface's (hycol/loop/board.h). */
#define SOCKETCAN_ERR_INTERFACE (-1) /* no such interface, or it is down */
#define SOCKETCAN_ERR_SOCKET (-2)    /* socket(), setsockopt() or bind() failed: errno says why */
#define SOCKETCAN_ERR_FRAME (-3)     /* a frame SocketCAN cannot carry (length, id) */
#define SOCKETCAN_ERR_BUS (-4)       /* an error frame, or a read/write error other than "try again" */

typedef struct {
  int fd;
  bool fd_frames;          /* the interface's MTU takes CAN FD frames */
  uint32_t error_frames;   /* error frames received (CAN_ERR_FLAG) */
  uint32_t last_error_id;  /* the last one's can_id (CAN_ERR_* class bits) */
} socketcan_bus;

/* Opens and binds a raw socket on interface `name` ("vcan0"), non-blocking.
 * 0 or a SOCKETCAN_ERR_*. */
int32_t socketcan_open(socketcan_bus* bus, const char* name);
void socketcan_close(socketcan_bus* bus);

/* 0 sent, HYCOL_BOARD_BUSY when the socket's queue is full, else a
 * SOCKETCAN_ERR_*. */
int32_t socketcan_send(socketcan_bus* bus, const hycol_can_frame* frame);
/* 1 a frame, 0 nothing pending, SOCKETCAN_ERR_BUS for an error frame (counted)
 * or a read error. */
int32_t socketcan_receive(socketcan_bus* bus, hycol_can_frame* frame);

/* The conversions (pure, host-tested): hycol_can_frame -> the kernel's frame
 * (its size, CAN_MTU or CANFD_MTU, in *size), and back. An FD frame needs an
 * FD length; a classic one at most 8 bytes. */
int32_t socketcan_to_kernel(const hycol_can_frame* in, struct canfd_frame* out, uint32_t* size);
int32_t socketcan_from_kernel(const struct canfd_frame* in, uint32_t size, hycol_can_frame* out);

#endif /* LINUX_VCAN_SOCKETCAN_H */
