/* The gateway loop on QEMU mps2-an386 over SLCAN lines (docs/qemu-slcan.md):
 * the robot's configuration and model (HYCOL_IMAGE_*, CMakeLists.txt), its
 * motor buses on UART0/UART1, the host bus and the tick on the control line
 * (UART2). Idle in WFI until a UART interrupt; a tick per sync line, at the
 * sync's time, once the frames the sync counts have arrived; SysTick runs
 * during the tick only, to count its instructions (-icount shift=0). */
#include <stdbool.h>
#include <stdint.h>

#include HYCOL_IMAGE_HEADER
#include "control_line.h"
#include "hycol/loop/gateway.h"
#include "qemu_mps2/board.h"
#include "serial_board.h"
#include "uart.h"

#define REG32(addr) (*(volatile uint32_t*)(addr))
#define SYST_CSR REG32(0xE000E010u)
#define SCB_ICSR REG32(0xE000ED04u)
#define ICSR_PENDSTCLR (1u << 25)

#ifndef HYCOL_IMAGE_NAME
#define HYCOL_IMAGE_NAME "?"
#endif

static hycol_gateway gateway;
static serial_board sb;
static hycol_board board;
static cl_line out;

typedef struct {
  bool pending; /* a sync read, its tick not run yet: the control line waits */
  uint64_t time_us;
  uint32_t counts[CL_MAX_MOTOR_BUSES];
} sync_request;

static sync_request pending_sync;
static bool synced;          /* a tick has run */
static uint64_t last_sync_us; /* its time */
static uint64_t next_row_us;  /* the next R line at the first tick at or after it */

/* The board's counters to QEMU's console (semihosting). */
static void report_counters(void) {
  for (uint32_t u = 0; u < QEMU_UART_COUNT; ++u) (void)qemu_uart_tx_idle(u);
  static cl_line l;
  cl_begin(&l, 'h');
  cl_str(&l, "ycol-qemu-gateway " HYCOL_IMAGE_NAME ": board errors ");
  cl_u64(&l, sb.board_errors);
  cl_str(&l, " (too long, malformed, queue full, control, sync, tx timeout:");
  for (uint32_t k = 0; k < (uint32_t)SB_ERR_KINDS; ++k) {
    cl_char(&l, ' ');
    cl_u64(&l, sb.errors[k]);
  }
  cl_str(&l, "), rx stalls");
  for (uint32_t u = 0; u < QEMU_UART_COUNT; ++u) {
    cl_char(&l, ' ');
    cl_u64(&l, qemu_uart_rx_stalls(u));
  }
  cl_str(&l, ", slcan commands ");
  cl_u64(&l, sb.commands);
  cl_char(&l, '\n');
  l.text[l.len < CL_MAX_OUT_LINE ? l.len : CL_MAX_OUT_LINE - 1u] = '\0';
  board_puts(l.text);
}

/* QEMU's exit status: 0, or 1 when the board counted an error. */
static __attribute__((noreturn)) void finish(int status) {
  report_counters();
  board_exit(status);
}

/* The end of a run (Q): a system reset (ARMv7-M AIRCR SYSRESETREQ), so that
 * the next run starts from BOOT in a fresh machine, as a board powered up
 * again; QEMU reloads the image and keeps its serial lines. */
#define SCB_AIRCR REG32(0xE000ED0Cu)
static __attribute__((noreturn)) void reset_for_next_run(void) {
  report_counters();
  for (uint32_t u = 0; u < QEMU_UART_COUNT; ++u) (void)qemu_uart_tx_idle(u);
  __asm__ volatile("dsb" ::: "memory");
  SCB_AIRCR = (0x05FAu << 16) | (1u << 2);
  __asm__ volatile("dsb" ::: "memory");
  for (;;) {
  }
}

static __attribute__((noreturn)) void refuse(const char* why) {
  serial_board_error(&sb, SB_ERR_CONTROL_LINE, why, false, 0u);
  board_puts("hycol-qemu-gateway " HYCOL_IMAGE_NAME ": ");
  board_puts(why);
  board_puts("\n");
  finish(1);
}

/* One tick at time_us with the UART interrupts held off (their bytes wait
 * in QEMU): its instructions, the gateway's only. */
static uint64_t run_tick(uint64_t time_us) {
  serial_board_begin_tick(&sb, time_us);
  __asm__ volatile("cpsid i" ::: "memory");
  board_icount_init();
  const uint64_t start = board_icount();
  hycol_gw_tick(&gateway, &board);
  const uint64_t end = board_icount();
  SYST_CSR = 0u; /* no timer while idle: QEMU would spin instead of sleeping */
  SCB_ICSR = ICSR_PENDSTCLR;
  __asm__ volatile("cpsie i" ::: "memory");
  return end - start;
}

static void tick(void) {
  serial_board_release(&sb, pending_sync.counts);
  const uint64_t t = pending_sync.time_us;
  const uint64_t instructions = run_tick(t);
  pending_sync.pending = false;
  synced = true;
  last_sync_us = t;
  serial_board_flush(&sb); /* the tick's frames: motor lines, host frames on the control line */
  if (t >= next_row_us) {
    cl_format_r(&out, &gateway, t);
    serial_board_write_control(&sb, &out);
    next_row_us = (t / 1000u + 1u) * 1000u;
  }
  uint32_t written[CL_MAX_MOTOR_BUSES];
  serial_board_written(&sb, written);
  cl_format_a(&out, &gateway, written, sb.motor_bus_count, instructions);
  serial_board_write_control(&sb, &out);
}

/* Hello (H<robot>): at start-up, and on '?' (a line sent before the link
 * connected is lost); the link waits for it before its first line. */
static void hello(void) {
  cl_begin(&out, 'H');
  cl_str(&out, HYCOL_IMAGE_NAME);
  cl_end(&out);
  serial_board_write_control(&sb, &out);
}

static void control_line(const char* line, uint32_t len) {
  static cl_downstream d;
  cl_parse(line, len, sb.motor_bus_count, &d);
  switch (d.kind) {
    case CL_EMPTY: break;
    case CL_SAFETY:
      if (synced)
        serial_board_error(&sb, SB_ERR_SYNC, "M: after the first sync", false, 0u);
      else
        hycol_gw_set_safety_torque(&gateway, d.safety);
      break;
    case CL_FRAME: (void)serial_board_push_host(&sb, &d.frame); break;
    case CL_SYNC:
      if (synced && d.time_us < last_sync_us) {
        serial_board_error(&sb, SB_ERR_SYNC, "sync: time goes backwards", false, 0u);
        break;
      }
      pending_sync.pending = true;
      pending_sync.time_us = d.time_us;
      for (uint32_t k = 0; k < CL_MAX_MOTOR_BUSES; ++k) pending_sync.counts[k] = d.counts[k];
      break;
    case CL_QUIT:
      cl_format_f(&out, &gateway, sb.board_errors);
      serial_board_write_control(&sb, &out);
      reset_for_next_run();
    case CL_EXIT: finish(sb.board_errors == 0u ? 0 : 1);
    case CL_HELLO: hello(); break;
    case CL_ERROR:
    default: serial_board_error(&sb, SB_ERR_CONTROL_LINE, d.why, false, 0u); break;
  }
}

int main(void) {
  qemu_uart_init();
  __asm__ volatile("cpsie i" ::: "memory");
  const char* why = serial_board_init(&sb, &HYCOL_IMAGE_CONFIG);
  if (why != 0) refuse(why);
  if (hycol_gw_init(&gateway, &HYCOL_IMAGE_CONFIG, &HYCOL_IMAGE_MODEL) != 0)
    refuse("config: the gateway refuses the configuration");
  board = serial_board_interface(&sb);
  board_puts("hycol-qemu-gateway " HYCOL_IMAGE_NAME ": ready\n");
  hello();
  for (;;) {
    serial_board_poll_motor_lines(&sb);
    const char* line;
    uint32_t len;
    while (!pending_sync.pending && serial_board_control_line(&sb, &line, &len)) control_line(line, len);
    if (pending_sync.pending && serial_board_arrived(&sb, pending_sync.counts)) {
      tick();
      continue;
    }
    /* Race-free idle: a byte that arrives after the check pends its
     * interrupt, which ends the WFI even masked, and is taken at cpsie. */
    __asm__ volatile("cpsid i" ::: "memory");
    if (!serial_board_has_input(&sb, pending_sync.pending)) __asm__ volatile("wfi" ::: "memory");
    __asm__ volatile("cpsie i" ::: "memory");
  }
}
