/* The hycol_board of the QEMU gateway (docs/qemu-slcan.md): every CAN bus
 * of the configuration on a CMSDK UART speaking SLCAN. The motor buses, in
 * configuration order, on UART0 and UART1 (plain SLCAN, slcand's commands
 * answered); the host bus on UART2, the control line, where its frames
 * travel as SLCAN lines among the control lines (control_line.h).
 *
 * Receive: a line assembler per UART; a motor line's frames go to its bus's
 * queue, numbered as they arrive, and the gateway sees a frame only once a
 * sync has counted it (serial_board_release): a tick sees what the link had
 * forwarded when it wrote the sync, whatever the order the UARTs' bytes
 * arrive in. Every line that starts with a frame letter counts as arrived,
 * even malformed or dropped (queue full), so that a sync's counts are met.
 *
 * Send: SLCAN encoded into a per-bus transmit buffer (as a CAN
 * controller's FIFO: HYCOL_BOARD_BUSY when full), written to the UARTs by
 * serial_board_flush after the tick, so that the tick's instruction count
 * is the gateway's, not the UART's. */
#ifndef QEMU_MPS2_GATEWAY_SERIAL_BOARD_H
#define QEMU_MPS2_GATEWAY_SERIAL_BOARD_H

#include <stdbool.h>
#include <stdint.h>

#include "control_line.h"
#include "hycol/can/frame.h"
#include "hycol/can/slcan.h"
#include "hycol/loop/board.h"
#include "hycol/loop/gateway_config.h"

#define SB_CONTROL_UART 2u
#define SB_RX_QUEUE 64u  /* frames per bus between syncs (>= CL_MAX_SYNC_FRAMES) */
#define SB_TX_BUFFER 1024u /* bytes per bus and tick */

_Static_assert(SB_RX_QUEUE >= CL_MAX_SYNC_FRAMES, "a sync's frames fit a bus's queue");

typedef struct {
  char text[HYCOL_SLCAN_MAX_LINE]; /* without the '\r' */
  uint32_t len;
  bool overlong; /* discarding up to the next '\r' */
  bool ended;    /* the line is complete: the next byte starts another */
} sb_assembler;

typedef struct {
  hycol_can_frame frame[SB_RX_QUEUE];
  uint32_t sequence[SB_RX_QUEUE]; /* the frame's arrival number on its bus */
  uint32_t head, tail;            /* free running */
  uint32_t arrived;               /* frame lines seen (stored or not) */
  uint32_t released;              /* frames counted by syncs: the gateway may read sequence < released */
} sb_rx_queue;

typedef struct {
  char text[SB_TX_BUFFER];
  uint32_t len;
} sb_tx_buffer;

/* Board errors by kind (their sum is board_errors). */
typedef enum {
  SB_ERR_LINE_TOO_LONG = 0,
  SB_ERR_FRAME_MALFORMED,
  SB_ERR_QUEUE_FULL,
  SB_ERR_CONTROL_LINE, /* a control line that could not be used (control_line.h's CL_ERROR) */
  SB_ERR_SYNC,         /* time backwards, M after the first sync */
  SB_ERR_TX_TIMEOUT,
  SB_ERR_KINDS
} sb_error_kind;

typedef struct {
  const hycol_gw_config* config;
  uint8_t uart_of_bus[HYCOL_GW_MAX_BUSES];
  uint8_t motor_bus[CL_MAX_MOTOR_BUSES]; /* configuration bus of UART k */
  uint32_t motor_bus_count;
  sb_assembler line[3];
  sb_rx_queue rx[HYCOL_GW_MAX_BUSES];
  sb_tx_buffer tx[HYCOL_GW_MAX_BUSES];
  uint32_t written[HYCOL_GW_MAX_BUSES]; /* frames sent this tick, per configuration bus */
  uint64_t now_us;
  uint32_t kicks;
  bool fault_output;
  uint32_t errors[SB_ERR_KINDS];
  uint32_t board_errors;
  uint32_t commands; /* SLCAN commands answered */
} serial_board;

/* Maps the configuration's buses onto the UARTs: NULL, or why it cannot (an
 * FD motor bus, more motor buses than CL_MAX_MOTOR_BUSES, ...). */
const char* serial_board_init(serial_board* sb, const hycol_gw_config* config);
hycol_board serial_board_interface(serial_board* sb);

/* Reads what the motor lines have received: frames queued, commands
 * answered. */
void serial_board_poll_motor_lines(serial_board* sb);
/* The next complete control line (without '\r') from the bytes received,
 * or false when none is complete yet. *line is valid until the next call. */
bool serial_board_control_line(serial_board* sb, const char** line, uint32_t* len);
/* Something to read: a byte on a motor line, or on the control line unless
 * control_paused. Main context, interrupts masked or not. */
bool serial_board_has_input(const serial_board* sb, bool control_paused);

/* A host-bus frame from the control line: queued (false, and counted,
 * when the queue is full). */
bool serial_board_push_host(serial_board* sb, const hycol_can_frame* frame);

/* The sync's counts (one per motor bus): have that many frames arrived on
 * each line since the previous sync's? Release them to the gateway. */
bool serial_board_arrived(const serial_board* sb, const uint32_t* counts);
void serial_board_release(serial_board* sb, const uint32_t* counts);

/* Before a tick: its time, the per-tick counts reset. After: the transmit
 * buffers written out (motor lines, then the host's frames on the control
 * line). written_per_motor_bus: the tick's frames per motor bus. */
void serial_board_begin_tick(serial_board* sb, uint64_t now_us);
void serial_board_flush(serial_board* sb);
void serial_board_written(const serial_board* sb, uint32_t* written_per_motor_bus);

/* A line on the control line (text already ended by '\r'). */
void serial_board_write_control(serial_board* sb, const cl_line* l);
/* Counts a board error and reports it in an E line. */
void serial_board_error(serial_board* sb, sb_error_kind kind, const char* text, bool detail_valid, uint32_t detail);

#endif /* QEMU_MPS2_GATEWAY_SERIAL_BOARD_H */
