/* The STM32G474 FDCAN driver: one controller, polled (no interrupts), over
 * a register block and a message RAM given by pointer. On the MCU the board
 * passes STM32G474_FDCANn_BASE and STM32G474_FDCAN_RAM_BASE(n - 1); the host
 * tests pass arrays standing in for both.
 *
 * Configuration:
 *  - TX FIFO mode (frames leave in the order sent), 3 elements, no TX events;
 *  - RX FIFO 0 and 1, 3 elements each, blocking: a frame arriving at a full
 *    FIFO is dropped by the controller and counted here as lost;
 *  - no filters given: every data frame is accepted into FIFO 0; filters
 *    given: only frames matching one are accepted, into the FIFO the filter
 *    names, everything else is rejected in hardware. Splitting the expected
 *    ids over both FIFOs doubles what can arrive between two receive
 *    drains (6 frames instead of 3);
 *  - remote frames rejected in hardware (and skipped, counted, if one gets
 *    through anyway);
 *  - automatic retransmission on, ISO CRC (NISO 0), no test or monitoring
 *    modes; the kernel clock divider CKDIV stays at 1.
 *
 * Every call is bounded and none blocks but init's wait for the INIT bit
 * to cross the clock domains (at most STM32G474_FDCAN_INIT_WAIT_READS
 * reads). Not reentrant: one caller (the gateway loop) per controller. */
#ifndef STM32G474_FDCAN_H
#define STM32G474_FDCAN_H

#include <stdbool.h>
#include <stdint.h>

#include "hycol/can/frame.h"
#include "stm32g474/fdcan_message_ram.h"
#include "stm32g474/fdcan_timing.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Errors of this layer; init also returns the STM32G474_FDCAN_TIMING_ERR_*
 * and STM32G474_FDCAN_RAM_ERR_* of a rate or filter it cannot encode, and
 * send the STM32G474_FDCAN_RAM_ERR_* of a frame it cannot send. */
#define STM32G474_FDCAN_OK 0
#define STM32G474_FDCAN_ERR_ARGUMENT (-20)     /* null pointer, or filters null with a count */
#define STM32G474_FDCAN_ERR_FILTERS (-21)      /* over 28 11-bit or 8 29-bit filters, or a FIFO other than 0/1 */
#define STM32G474_FDCAN_ERR_INIT_TIMEOUT (-22) /* CCCR.INIT never read back: kernel clock not running? */
#define STM32G474_FDCAN_ERR_BUSY (-23)         /* TX FIFO full: the frame is dropped (HYCOL_BOARD_BUSY) */
#define STM32G474_FDCAN_ERR_OFFLINE (-24)      /* not initialized, or bus-off: the controller holds INIT */
#define STM32G474_FDCAN_ERR_NOT_FD (-25)       /* FD frame on a controller initialized without FD */
#define STM32G474_FDCAN_ERR_HARDWARE (-26)     /* a FIFO index or level register out of its range */

#define STM32G474_FDCAN_INIT_WAIT_READS 100000u

/* One acceptance filter: a frame matches when (frame id & mask) ==
 * (id & mask); a mask of 0x7FF (0x1FFFFFFF extended) matches one id. */
typedef struct {
  uint32_t id;
  uint32_t mask;
  bool extended; /* 29-bit id */
  uint8_t fifo;  /* RX FIFO 0 or 1 */
} stm32g474_fdcan_filter;

/* Event counters wrap modulo 2^32; the last_* and state fields are the
 * values of the latest poll. */
typedef struct {
  uint32_t frames_sent;      /* TX requests made */
  uint32_t frames_received;  /* data frames handed out by receive */
  uint32_t tx_full;          /* sends refused with STM32G474_FDCAN_ERR_BUSY */
  uint32_t rx_lost;          /* RFnL flags: a frame arrived at a full FIFO and was dropped */
  uint32_t rx_fifo_full;     /* RFnF flags: a FIFO filled up (a loss is near) */
  uint32_t rx_remote;        /* remote frames skipped */
  uint32_t protocol_errors;  /* ECR.CEL summed: errors the controller logged */
  uint32_t bus_offs;         /* bus-off entries (the controller set INIT) */
  uint32_t recoveries;       /* bus-off exits: the controller rejoined the bus */
  uint8_t last_tec;          /* transmit error counter */
  uint8_t last_rec;          /* receive error counter (0..127) */
  uint8_t last_error_code;   /* PSR.LEC 1..6 of the latest poll that saw an error (stuff, form, ack, bit1, bit0, CRC), else kept */
  uint8_t last_data_error_code; /* PSR.DLEC, the same for the data phase of BRS frames */
  bool receive_error_passive; /* ECR.RP */
  bool error_warning;        /* PSR.EW: a counter reached 96 */
  bool error_passive;        /* PSR.EP */
  bool bus_off;              /* PSR.BO */
} stm32g474_fdcan_counters;

/* The driver's state. Fields are read-only to callers. */
typedef struct {
  volatile uint32_t* regs;        /* the instance's register block */
  volatile uint32_t* message_ram; /* the instance's 0x350 bytes of SRAMCAN */
  stm32g474_fdcan_timing timing;
  stm32g474_fdcan_counters counters;
  bool running;         /* init succeeded */
  bool recovering;      /* INIT cleared after a bus-off, waiting for BO to clear */
  uint8_t next_rx_fifo; /* the FIFO receive looks at first, alternating */
} stm32g474_fdcan;

/* Stops the controller (INIT, then CCE), clears its message RAM, writes the
 * filters, the bit timing for `bitrate` and, when `fd`, `data_bitrate` from
 * the `kernel_hz` kernel clock, FD operation with bit-rate switching when
 * `fd`, FIFO modes and the global filter, clears the interrupt flags and
 * leaves INIT. The timing and the filters are checked before any register is
 * written. STM32G474_FDCAN_OK, or a negative error with the controller, when
 * it was touched, left in INIT. */
int32_t stm32g474_fdcan_init(stm32g474_fdcan* can, volatile uint32_t* regs, volatile uint32_t* message_ram,
                             uint32_t kernel_hz, uint32_t bitrate, uint32_t data_bitrate, bool fd,
                             const stm32g474_fdcan_filter* filters, uint8_t filter_count);

/* Queues `frame` in the TX FIFO's put element and requests it.
 * STM32G474_FDCAN_OK, STM32G474_FDCAN_ERR_BUSY when the FIFO is full,
 * STM32G474_FDCAN_ERR_OFFLINE when stopped or bus-off, _ERR_NOT_FD, or the
 * STM32G474_FDCAN_RAM_ERR_* of a frame the FDCAN cannot send. */
int32_t stm32g474_fdcan_send(stm32g474_fdcan* can, const hycol_can_frame* frame);

/* Takes the oldest frame of one RX FIFO (alternating between the two when
 * both hold frames) into *frame and frees its element. Counts lost and full
 * FIFO flags. 1 a frame was read, 0 none pending, or a negative error. */
int32_t stm32g474_fdcan_receive(stm32g474_fdcan* can, hycol_can_frame* frame);

/* Once a tick: error counters and states into can->counters, and bus-off
 * recovery: when the controller has gone bus-off (it sets INIT itself),
 * clears INIT so that it rejoins after 129 occurrences of 11 recessive bits;
 * counts the entry, and the exit when BO clears. Never waits. */
void stm32g474_fdcan_poll(stm32g474_fdcan* can);

/* True when initialized for FD with stm32g474_fdcan_timing_fd_ok timing
 * (TDC wherever the data rate wants it). The board decides from this and
 * from its clock's accuracy whether FD may be armed. */
bool stm32g474_fdcan_fd_ok(const stm32g474_fdcan* can);

#ifdef __cplusplus
}
#endif

#endif /* STM32G474_FDCAN_H */
