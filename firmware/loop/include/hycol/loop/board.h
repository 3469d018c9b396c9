/* The board under the gateway loop: what a board layer in boards/ provides
 * (the STM32G474's FDCAN, SocketCAN on Linux, a scripted board in the host
 * tests). A function table, so that one loop binary serves every board and
 * the portable logic never includes a board header.
 *
 * Every call is non-blocking and bounded. Buses are numbered 0..bus_count-1
 * as in the gateway config. */
#ifndef HYCOL_LOOP_BOARD_H
#define HYCOL_LOOP_BOARD_H

#include <stdbool.h>
#include <stdint.h>

#include "hycol/can/frame.h"

#ifdef __cplusplus
extern "C" {
#endif

/* send: 0 queued, HYCOL_BOARD_BUSY when the transmit queue is full (the
 * frame is dropped and counted by the loop), another negative value on a bus
 * error. receive: 1 a frame was read, 0 nothing pending, negative on error. */
#define HYCOL_BOARD_BUSY (-100)

typedef struct {
  void* context;
  int32_t (*send)(void* context, uint8_t bus, const hycol_can_frame* frame);
  int32_t (*receive)(void* context, uint8_t bus, hycol_can_frame* frame);
  uint64_t (*now_us)(void* context); /* monotonic */
  void (*watchdog_kick)(void* context);
  void (*fault_output)(void* context, bool on); /* LED / GPIO: on while not ARMED */
} hycol_board;

#ifdef __cplusplus
}
#endif

#endif /* HYCOL_LOOP_BOARD_H */
