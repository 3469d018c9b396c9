/* The control line of docs/qemu-slcan.md (UART2): the link's lines parsed
 * (M0/M1, host frames, Y sync, Q), the board's lines formatted (R, A, F, E).
 * No printf: decimal and hex by hand, floats as the 8 upper-case hex digits
 * of their IEEE-754 bits. */
#ifndef QEMU_MPS2_GATEWAY_CONTROL_LINE_H
#define QEMU_MPS2_GATEWAY_CONTROL_LINE_H

#include <stdbool.h>
#include <stdint.h>

#include "hycol/can/frame.h"
#include "hycol/loop/gateway.h"

/* Motor buses a sync counts frames for: one UART each (UART0, UART1). */
#define CL_MAX_MOTOR_BUSES 2u
/* The most frames a sync may count on one bus: what a bus's receive queue
 * holds between two syncs (serial_board.h). */
#define CL_MAX_SYNC_FRAMES 64u
/* The longest line the board writes (R with HYCOL_MAX_JOINTS torques). */
#define CL_MAX_OUT_LINE 320u

/* ------------------------------------------------------------- parsing */

typedef enum {
  CL_EMPTY = 0, /* an empty line: ignored */
  CL_SAFETY,    /* M0 / M1: safety */
  CL_FRAME,     /* a host-bus frame: frame */
  CL_SYNC,      /* Y: time_us, counts[motor_buses] */
  CL_QUIT,      /* Q: the run's end; the board resets for the next one */
  CL_EXIT,      /* X: QEMU exits */
  CL_HELLO,     /* ?: the board answers H<robot> (as after a reset) */
  CL_ERROR      /* unusable: why */
} cl_kind;

typedef struct {
  cl_kind kind;
  bool safety;
  uint64_t time_us;
  uint32_t counts[CL_MAX_MOTOR_BUSES];
  hycol_can_frame frame;
  const char* why; /* CL_ERROR: a short reason for the E line */
} cl_downstream;

/* One line from the link (without its '\r'); a sync must carry exactly
 * motor_buses counts, each at most CL_MAX_SYNC_FRAMES. */
void cl_parse(const char* line, uint32_t len, uint32_t motor_buses, cl_downstream* out);

/* ---------------------------------------------------------- formatting */

typedef struct {
  char text[CL_MAX_OUT_LINE];
  uint32_t len;
  bool overflow; /* something did not fit: the line is cut short */
} cl_line;

void cl_begin(cl_line* l, char letter);
void cl_char(cl_line* l, char c);
void cl_str(cl_line* l, const char* s);
void cl_u64(cl_line* l, uint64_t v);            /* decimal */
void cl_hex(cl_line* l, uint32_t v);            /* upper-case hex, no leading zeros */
void cl_float(cl_line* l, float v);             /* 8 upper-case hex digits of the bits */
void cl_end(cl_line* l);                        /* the '\r' (always fits) */

/* R: t_us, state, active, closest capsule pair and distance, closest
 * joint-space pair and distance (empty when the model did not run), each
 * joint's safety torque as sent. */
void cl_format_r(cl_line* l, const hycol_gateway* gw, uint64_t t_us);
/* A: tick, state, latched (hex), frames written per motor bus, instructions. */
void cl_format_a(cl_line* l, const hycol_gateway* gw, const uint32_t* written, uint32_t motor_buses,
                 uint64_t instructions);
/* F: the gateway's counters, its fault counts, the board's errors. */
void cl_format_f(cl_line* l, const hycol_gateway* gw, uint32_t board_errors);
/* E: text (and an optional decimal detail; detail_valid false for none). */
void cl_format_e(cl_line* l, const char* text, bool detail_valid, uint32_t detail);

#endif /* QEMU_MPS2_GATEWAY_CONTROL_LINE_H */
