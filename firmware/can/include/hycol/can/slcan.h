/* SLCAN (the Lawicel ASCII serial-line CAN protocol of common USB–CAN
 * adapters and Linux's slcan driver): one frame or command a line, ended by
 * '\r'. hycol speaks it where a board has a serial line instead of a CAN
 * controller (the QEMU board, boards/qemu-mps2, docs/qemu-slcan.md).
 *
 * Frames (hex digits, upper case written, either case read):
 *   tIIILDD..    classic, 11-bit id III, DLC L (0..8), L data bytes
 *   TIIIIIIIILDD.. classic, 29-bit id
 *   rIIIL / RIIIIIIIIL  remote request (decoded and reported, never sent by hycol)
 *   dIIIL.. / DIIIIIIIIL..  CAN FD without bit-rate switch, DLC digit 0..F
 *   bIIIL.. / BIIIIIIIIL..  CAN FD with bit-rate switch
 * The d/D/b/B lines are the FD extension of CANable-style adapters; Linux's
 * slcan driver knows only t/T/r/R (classic), so the FD lines are for hycol's
 * own peers.
 * Anything else is a command (O, C, S8, V, N, ...) and is handed to the
 * caller as text.
 *
 * Conventions of hycol/can: no heap, no recursion, bounded loops, named
 * negative errors (hycol/can/frame.h), outputs untouched on an error. */
#ifndef HYCOL_CAN_SLCAN_H
#define HYCOL_CAN_SLCAN_H

#include <stdint.h>

#include "hycol/can/frame.h"

#ifdef __cplusplus
extern "C" {
#endif

/* The longest frame line: 'B', 8 id digits, the DLC digit, 128 data digits,
 * '\r'. */
#define HYCOL_SLCAN_MAX_LINE 139u

/* Writes frame's line, '\r' included (no terminating 0), into out[0..cap):
 * its length, or HYCOL_CAN_ERR_ARGUMENT (null, id beyond its width, flags
 * BRS without FD), HYCOL_CAN_ERR_LENGTH (len not expressible: > 8 classic,
 * not an FD length), HYCOL_CAN_ERR_CAPACITY (cap too small). */
int32_t hycol_slcan_encode(const hycol_can_frame* frame, char* out, uint32_t cap);

typedef enum {
  HYCOL_SLCAN_FRAME = 0,   /* a data frame, in *frame */
  HYCOL_SLCAN_REMOTE = 1,  /* a remote request: id and flags in *frame, len the requested DLC's length */
  HYCOL_SLCAN_COMMAND = 2  /* not a frame: the caller reads the line itself */
} hycol_slcan_kind;

/* Decodes one line of len characters, without its '\r': HYCOL_SLCAN_FRAME,
 * _REMOTE or _COMMAND, or HYCOL_CAN_ERR_MALFORMED (a frame letter followed by
 * a wrong length or a non-hex digit, an id beyond its width, a DLC beyond
 * the frame kind's). */
int32_t hycol_slcan_decode(const char* line, uint32_t len, hycol_can_frame* frame);

#ifdef __cplusplus
}
#endif

#endif /* HYCOL_CAN_SLCAN_H */
