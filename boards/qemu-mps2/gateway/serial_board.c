/* The hycol_board over the UARTs, see serial_board.h. */
#include "serial_board.h"

#include <stddef.h>
#include <string.h>

#include "uart.h"

/* --------------------------------------------------------- assembling */

typedef enum { LINE_NONE = 0, LINE_READY, LINE_OVERLONG } line_event;

/* One byte into a line: LINE_READY when '\r' ended a line (in a->text,
 * a->len; reset by the next byte), LINE_OVERLONG when it ended one longer
 * than HYCOL_SLCAN_MAX_LINE (its first characters in a->text). '\n' is
 * skipped (a peer that ends lines with "\r\n"). */
static line_event assemble(sb_assembler* a, uint8_t c) {
  if (a->ended) {
    a->len = 0u;
    a->overlong = false;
    a->ended = false;
  }
  if (c == (uint8_t)'\r') {
    a->ended = true;
    return a->overlong ? LINE_OVERLONG : LINE_READY;
  }
  if (c == (uint8_t)'\n' || a->overlong) return LINE_NONE;
  if (a->len < HYCOL_SLCAN_MAX_LINE - 1u) { /* the longest line without its '\r' */
    a->text[a->len++] = (char)c;
  } else {
    a->overlong = true;
  }
  return LINE_NONE;
}

static bool frame_letter(char c) {
  return c == 't' || c == 'T' || c == 'r' || c == 'R' || c == 'd' || c == 'D' || c == 'b' || c == 'B';
}

/* ------------------------------------------------------------- queues */

static bool queue_push(sb_rx_queue* q, const hycol_can_frame* f) {
  const uint32_t seq = q->arrived++;
  if (q->head - q->tail >= SB_RX_QUEUE) return false;
  q->frame[q->head % SB_RX_QUEUE] = *f;
  q->sequence[q->head % SB_RX_QUEUE] = seq;
  ++q->head;
  return true;
}

/* ------------------------------------------------------------- errors */

void serial_board_write_control(serial_board* sb, const cl_line* l) {
  if (qemu_uart_write(SB_CONTROL_UART, l->text, l->len) != 0) {
    ++sb->errors[SB_ERR_TX_TIMEOUT];
    ++sb->board_errors;
  }
}

void serial_board_error(serial_board* sb, sb_error_kind kind, const char* text, bool detail_valid, uint32_t detail) {
  if ((uint32_t)kind < (uint32_t)SB_ERR_KINDS) ++sb->errors[kind];
  ++sb->board_errors;
  static cl_line line;
  cl_format_e(&line, text, detail_valid, detail);
  serial_board_write_control(sb, &line);
}

/* ---------------------------------------------------------- the board */

static int32_t board_send(void* context, uint8_t bus, const hycol_can_frame* frame) {
  serial_board* sb = (serial_board*)context;
  if (bus >= sb->config->bus_count || frame == NULL) return HYCOL_CAN_ERR_ARGUMENT;
  sb_tx_buffer* tx = &sb->tx[bus];
  const int32_t n = hycol_slcan_encode(frame, tx->text + tx->len, SB_TX_BUFFER - tx->len);
  if (n == HYCOL_CAN_ERR_CAPACITY) return HYCOL_BOARD_BUSY;
  if (n < 0) return n;
  tx->len += (uint32_t)n;
  ++sb->written[bus];
  return 0;
}

static int32_t board_receive(void* context, uint8_t bus, hycol_can_frame* frame) {
  serial_board* sb = (serial_board*)context;
  if (bus >= sb->config->bus_count || frame == NULL) return HYCOL_CAN_ERR_ARGUMENT;
  sb_rx_queue* q = &sb->rx[bus];
  if (q->head == q->tail) return 0;
  const uint32_t at = q->tail % SB_RX_QUEUE;
  if ((int32_t)(q->sequence[at] - q->released) >= 0) return 0; /* not counted by a sync yet */
  *frame = q->frame[at];
  ++q->tail;
  return 1;
}

static uint64_t board_now(void* context) { return ((serial_board*)context)->now_us; }
static void board_kick(void* context) { ++((serial_board*)context)->kicks; }
static void board_fault_output(void* context, bool on) { ((serial_board*)context)->fault_output = on; }

const char* serial_board_init(serial_board* sb, const hycol_gw_config* config) {
  memset(sb, 0, sizeof *sb);
  if (config == NULL || config->bus_count == 0u || config->bus_count > HYCOL_GW_MAX_BUSES ||
      config->host_bus >= config->bus_count)
    return "config: bad bus count or host bus";
  sb->config = config;
  for (uint8_t b = 0; b < config->bus_count; ++b) {
    if (b == config->host_bus) {
      sb->uart_of_bus[b] = (uint8_t)SB_CONTROL_UART;
      continue;
    }
    if (config->buses[b].fd != 0u) return "config: a CAN FD motor bus (the motor lines carry classic frames only)";
    if (sb->motor_bus_count >= CL_MAX_MOTOR_BUSES) return "config: more motor buses than motor UARTs (2)";
    sb->uart_of_bus[b] = (uint8_t)sb->motor_bus_count;
    sb->motor_bus[sb->motor_bus_count++] = b;
  }
  return NULL;
}

hycol_board serial_board_interface(serial_board* sb) {
  const hycol_board b = {sb, board_send, board_receive, board_now, board_kick, board_fault_output};
  return b;
}

/* ------------------------------------------------------ the motor lines */

static void answer(uint32_t uart, const char* text) {
  /* A timeout here only loses slcand's answer: counted by the UART. */
  (void)qemu_uart_write(uart, text, (uint32_t)strlen(text));
}

static void motor_line(serial_board* sb, uint32_t uart, const sb_assembler* a, line_event ev) {
  sb_rx_queue* q = &sb->rx[sb->motor_bus[uart]];
  if (ev == LINE_OVERLONG) {
    if (frame_letter(a->text[0])) ++q->arrived; /* it stood for a frame the link counted */
    serial_board_error(sb, SB_ERR_LINE_TOO_LONG, "motor line: line too long, bus", true, sb->motor_bus[uart]);
    return;
  }
  if (a->len == 0u) return;
  hycol_can_frame f;
  const int32_t r = hycol_slcan_decode(a->text, a->len, &f);
  if (r == HYCOL_SLCAN_FRAME) {
    if (!queue_push(q, &f)) serial_board_error(sb, SB_ERR_QUEUE_FULL, "motor line: queue full, bus", true, sb->motor_bus[uart]);
  } else if (r == HYCOL_SLCAN_REMOTE) {
    ++q->arrived; /* counted, not for the gateway */
  } else if (r == HYCOL_SLCAN_COMMAND) {
    ++sb->commands;
    switch (a->text[0]) {
      case 'V': answer(uart, "V1013\r"); break;
      case 'v': answer(uart, "v1013\r"); break;
      case 'N': answer(uart, "NQEMU\r"); break;
      case 'F': answer(uart, "F00\r"); break;
      default: answer(uart, "\r"); break; /* C, O, L, Sn, sxxyy, X, Z, M, m, ... */
    }
  } else {
    ++q->arrived;
    serial_board_error(sb, SB_ERR_FRAME_MALFORMED, "motor line: malformed frame, bus", true, sb->motor_bus[uart]);
  }
}

void serial_board_poll_motor_lines(serial_board* sb) {
  for (uint32_t u = 0; u < SB_CONTROL_UART; ++u) {
    uint8_t c;
    for (uint32_t n = 0; n < QEMU_UART_RX_CAPACITY && qemu_uart_rx_pop(u, &c); ++n) {
      if (u >= sb->motor_bus_count) continue; /* a UART without a bus: read and dropped */
      const line_event ev = assemble(&sb->line[u], c);
      if (ev != LINE_NONE) motor_line(sb, u, &sb->line[u], ev);
    }
  }
}

bool serial_board_control_line(serial_board* sb, const char** line, uint32_t* len) {
  sb_assembler* a = &sb->line[SB_CONTROL_UART];
  uint8_t c;
  for (uint32_t n = 0; n < QEMU_UART_RX_CAPACITY && qemu_uart_rx_pop(SB_CONTROL_UART, &c); ++n) {
    const line_event ev = assemble(a, c);
    if (ev == LINE_OVERLONG) {
      serial_board_error(sb, SB_ERR_LINE_TOO_LONG, "control line: line too long", false, 0u);
    } else if (ev == LINE_READY) {
      *line = a->text;
      *len = a->len;
      return true;
    }
  }
  return false;
}

bool serial_board_has_input(const serial_board* sb, bool control_paused) {
  (void)sb;
  for (uint32_t u = 0; u < SB_CONTROL_UART; ++u)
    if (qemu_uart_rx_pending(u)) return true;
  return !control_paused && qemu_uart_rx_pending(SB_CONTROL_UART);
}

bool serial_board_push_host(serial_board* sb, const hycol_can_frame* frame) {
  sb_rx_queue* q = &sb->rx[sb->config->host_bus];
  const bool ok = queue_push(q, frame);
  q->released = q->arrived; /* the control line is in order: every host frame before a sync is the tick's */
  if (!ok) serial_board_error(sb, SB_ERR_QUEUE_FULL, "control line: host queue full", false, 0u);
  return ok;
}

/* ------------------------------------------------------------ the sync */

bool serial_board_arrived(const serial_board* sb, const uint32_t* counts) {
  for (uint32_t k = 0; k < sb->motor_bus_count; ++k) {
    const sb_rx_queue* q = &sb->rx[sb->motor_bus[k]];
    if (q->arrived - q->released < counts[k]) return false;
  }
  return true;
}

void serial_board_release(serial_board* sb, const uint32_t* counts) {
  for (uint32_t k = 0; k < sb->motor_bus_count; ++k) sb->rx[sb->motor_bus[k]].released += counts[k];
}

void serial_board_begin_tick(serial_board* sb, uint64_t now_us) {
  sb->now_us = now_us;
  for (uint32_t b = 0; b < HYCOL_GW_MAX_BUSES; ++b) {
    sb->written[b] = 0u;
    sb->tx[b].len = 0u;
  }
}

void serial_board_flush(serial_board* sb) {
  for (uint32_t k = 0; k < sb->motor_bus_count; ++k) {
    const sb_tx_buffer* tx = &sb->tx[sb->motor_bus[k]];
    if (qemu_uart_write(k, tx->text, tx->len) != 0)
      serial_board_error(sb, SB_ERR_TX_TIMEOUT, "motor line: transmit timeout, bus", true, sb->motor_bus[k]);
  }
  const sb_tx_buffer* host = &sb->tx[sb->config->host_bus];
  if (qemu_uart_write(SB_CONTROL_UART, host->text, host->len) != 0) {
    ++sb->errors[SB_ERR_TX_TIMEOUT];
    ++sb->board_errors;
  }
  for (uint32_t b = 0; b < HYCOL_GW_MAX_BUSES; ++b) sb->tx[b].len = 0u;
}

void serial_board_written(const serial_board* sb, uint32_t* written_per_motor_bus) {
  for (uint32_t k = 0; k < CL_MAX_MOTOR_BUSES; ++k)
    written_per_motor_bus[k] = k < sb->motor_bus_count ? sb->written[sb->motor_bus[k]] : 0u;
}
