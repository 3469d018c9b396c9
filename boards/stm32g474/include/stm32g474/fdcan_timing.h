/* FDCAN bit timing: prescalers and segments for a nominal (arbitration) and
 * a data-phase bit rate from the FDCAN kernel clock, as NBTP, DBTP and TDCR
 * words (RM0440 §44.3, bit timing and transmitter delay compensation;
 * §44.4, NBTP, DBTP and TDCR).
 *
 * Rules:
 *  - exact rates only: kernel_hz must be an integer number of time quanta
 *    per bit, or the rate is refused (an approximate rate spends the
 *    oscillator tolerance budget before the clock has drifted at all);
 *  - the smallest prescaler whose tq count fits the segment ranges, i.e.
 *    the most tq per bit (finest resynchronization);
 *  - nominal sample point 80 % (the usual arbitration-phase choice), data
 *    phase 75 %: the data phase has no arbitration, so its sample point
 *    need not wait out the bus's round trip, and the longer phase 2 (= SJW)
 *    buys clock tolerance; the sample position rounds to the nearest tq and
 *    must fit the segment ranges as it is, without clamping;
 *  - SJW = phase segment 2 in both phases;
 *  - transmitter delay compensation for data rates above 1 Mbit/s, which
 *    the FDCAN allows only with a data prescaler of 1 or 2; its offset TDCO
 *    is the sample point's position in kernel clock periods (mtq),
 *    (1 + DTSEG1) * DBRP, and the filter window TDCF stays 0 (off).
 *
 * With a 170 MHz kernel clock (the G474's full speed), worked out in
 * tests/host/test_stm32g474_fdcan_timing.cpp:
 *   nominal 1 Mbit/s: prescaler 1, 170 tq (135 + 34 + sync), SP 80.0 %,
 *                     NBTP 0x42008621; 500 kbit/s: prescaler 2, 170 tq.
 *   data 5 Mbit/s:  DBRP 1, 34 tq (25 + 8 + sync), SP 76.5 %, TDC on,
 *                   TDCO 26 mtq: DBTP 0x00801877, TDCR 0x00001A00.
 *   data 2 Mbit/s:  DBRP 5, 17 tq (12 + 4 + sync), SP 76.5 %, DBTP
 *                   0x00040B33; no TDC possible (85 mtq per bit do not
 *                   divide into <= 49 tq with DBRP <= 2): tdc_unavailable.
 *   data 10 Mbit/s: DBRP 1, 17 tq, TDC on (TDCO 13).
 * Refused at 170 MHz (not an integer number of kernel clocks per bit):
 *   data 4 Mbit/s (42.5 clocks) and 8 Mbit/s (21.25), nominal 800 kbit/s
 *   (212.5). At 85 MHz: 1 Mbit/s nominal (85 tq, NBTP 0x20004210) and
 *   5 Mbit/s data (17 tq, TDC) are reached, 2, 4 and 8 Mbit/s are not
 *   (42.5, 21.25, 10.625 clocks). A 160 MHz or 80 MHz kernel clock reaches
 *   all of 1, 2, 4, 5 and 8 Mbit/s. */
#ifndef STM32G474_FDCAN_TIMING_H
#define STM32G474_FDCAN_TIMING_H

#include <stdbool.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

/* Errors: named, negative, int32_t (libcanard style). */
#define STM32G474_FDCAN_TIMING_OK 0
#define STM32G474_FDCAN_TIMING_ERR_ARGUMENT (-1)            /* null output, zero clock or rate, data rate below nominal, nominal above 1 Mbit/s */
#define STM32G474_FDCAN_TIMING_ERR_NOMINAL_UNREACHABLE (-2) /* no exact nominal timing within NBTP's ranges */
#define STM32G474_FDCAN_TIMING_ERR_DATA_UNREACHABLE (-3)    /* no exact data timing within DBTP's ranges */

/* The segment ranges of RM0440's NBTP and DBTP, in tq (the register holds
 * the value minus one), and the shortest bits this module accepts:
 * 8 tq nominal (ISO 11898-1's classical minimum), 5 tq in the data phase. */
#define STM32G474_FDCAN_NOMINAL_PRESCALER_MAX 512u
#define STM32G474_FDCAN_NOMINAL_SEG1_MAX 256u
#define STM32G474_FDCAN_NOMINAL_SEG2_MAX 128u
#define STM32G474_FDCAN_NOMINAL_TQ_MIN 8u
#define STM32G474_FDCAN_DATA_PRESCALER_MAX 32u
#define STM32G474_FDCAN_DATA_SEG1_MAX 32u
#define STM32G474_FDCAN_DATA_SEG2_MAX 16u
#define STM32G474_FDCAN_DATA_TQ_MIN 5u
#define STM32G474_FDCAN_TDC_PRESCALER_MAX 2u          /* TDC needs DBRP 1 or 2 */
#define STM32G474_FDCAN_TDC_ABOVE_BITRATE 1000000u    /* data rates above this want TDC */
#define STM32G474_FDCAN_NOMINAL_SAMPLE_PERMILLE 800u
#define STM32G474_FDCAN_DATA_SAMPLE_PERMILLE 750u

/* One phase's timing, in tq (not minus one). bit_tq = 1 + seg1 + seg2. */
typedef struct {
  uint16_t prescaler;       /* kernel clocks per tq */
  uint16_t bit_tq;          /* tq per bit */
  uint16_t seg1;            /* propagation + phase segment 1 */
  uint16_t seg2;            /* phase segment 2 */
  uint16_t sjw;             /* resynchronization jump width (= seg2) */
  uint16_t sample_permille; /* (1 + seg1) / bit_tq, rounded to the nearest permille */
} stm32g474_fdcan_phase_timing;

typedef struct {
  uint32_t nbtp; /* NBTP word */
  uint32_t dbtp; /* DBTP word, TDC bit included; the reset value 0x00000A33 without FD */
  uint32_t tdcr; /* TDCR word; 0 when TDC is off */
  stm32g474_fdcan_phase_timing nominal;
  stm32g474_fdcan_phase_timing data; /* all zero without FD */
  bool fd;              /* the data phase was computed */
  bool tdc;             /* transmitter delay compensation enabled */
  uint8_t tdc_offset;   /* TDCO, mtq; 0 when TDC is off */
  bool tdc_unavailable; /* the data rate wants TDC but its prescaler exceeds 2 */
} stm32g474_fdcan_timing;

/* Computes the timing for `nominal_bitrate` (1..1 000 000 bit/s) and, when
 * `fd`, for `data_bitrate` (>= nominal_bitrate; ignored without FD) from a
 * `kernel_hz` FDCAN kernel clock (after CKDIV). STM32G474_FDCAN_TIMING_OK
 * and *out filled, or a negative STM32G474_FDCAN_TIMING_ERR_* with *out
 * untouched. */
int32_t stm32g474_fdcan_timing_compute(uint32_t kernel_hz, uint32_t nominal_bitrate, uint32_t data_bitrate,
                                       bool fd, stm32g474_fdcan_timing* out);

/* True when `timing` runs FD with nothing to qualify: a data phase above
 * 1 Mbit/s has TDC. Whether the clock is accurate enough for the data rate
 * (crystal versus HSI) is the caller's knowledge and its decision. */
bool stm32g474_fdcan_timing_fd_ok(const stm32g474_fdcan_timing* timing);

#ifdef __cplusplus
}
#endif

#endif /* STM32G474_FDCAN_TIMING_H */
