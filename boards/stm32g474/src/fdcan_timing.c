#include "stm32g474/fdcan_timing.h"

#include "stm32g474/fdcan_regs.h"

#define NOMINAL_BITRATE_MAX 1000000u /* ISO 11898-1: the arbitration phase stays classical */

typedef struct {
  uint32_t prescaler_max;
  uint32_t seg1_max;
  uint32_t seg2_max;
  uint32_t tq_min;
  uint32_t sample_permille;
} phase_limits;

static const phase_limits kNominal = {STM32G474_FDCAN_NOMINAL_PRESCALER_MAX, STM32G474_FDCAN_NOMINAL_SEG1_MAX,
                                      STM32G474_FDCAN_NOMINAL_SEG2_MAX, STM32G474_FDCAN_NOMINAL_TQ_MIN,
                                      STM32G474_FDCAN_NOMINAL_SAMPLE_PERMILLE};
static const phase_limits kData = {STM32G474_FDCAN_DATA_PRESCALER_MAX, STM32G474_FDCAN_DATA_SEG1_MAX,
                                   STM32G474_FDCAN_DATA_SEG2_MAX, STM32G474_FDCAN_DATA_TQ_MIN,
                                   STM32G474_FDCAN_DATA_SAMPLE_PERMILLE};

/* Splits bit_tq at the target sample point (nearest tq). 1 when both
 * segments fit their ranges unclamped: a clamped split would move the
 * sample point far from the target, and a larger prescaler fits it better. */
static int split(uint32_t bit_tq, const phase_limits* limits, stm32g474_fdcan_phase_timing* out) {
  const uint32_t sample_tq = (bit_tq * limits->sample_permille + 500u) / 1000u; /* sync + seg1 */
  if (sample_tq < 2u || sample_tq >= bit_tq) return 0;
  const uint32_t seg1 = sample_tq - 1u;
  const uint32_t seg2 = bit_tq - sample_tq;
  if (seg1 > limits->seg1_max || seg2 > limits->seg2_max) return 0;
  out->bit_tq = (uint16_t)bit_tq;
  out->seg1 = (uint16_t)seg1;
  out->seg2 = (uint16_t)seg2;
  out->sjw = (uint16_t)seg2;
  out->sample_permille = (uint16_t)((sample_tq * 1000u + bit_tq / 2u) / bit_tq);
  return 1;
}

/* The smallest prescaler giving an exact, splittable bit. Bounded by
 * prescaler_max (512). 1 found, 0 the rate is unreachable. */
static int find_phase(uint32_t kernel_hz, uint32_t bitrate, const phase_limits* limits,
                      stm32g474_fdcan_phase_timing* out) {
  if (kernel_hz % bitrate != 0u) return 0;
  const uint32_t clocks_per_bit = kernel_hz / bitrate;
  for (uint32_t prescaler = 1u; prescaler <= limits->prescaler_max; ++prescaler) {
    if (clocks_per_bit % prescaler != 0u) continue;
    const uint32_t bit_tq = clocks_per_bit / prescaler;
    if (bit_tq < limits->tq_min) return 0; /* only shorter bits follow */
    /* bit_tq > 0xFFFF cannot split within the ranges: no overflow below. */
    if (bit_tq > 1u + limits->seg1_max + limits->seg2_max) continue;
    if (split(bit_tq, limits, out)) {
      out->prescaler = (uint16_t)prescaler;
      return 1;
    }
  }
  return 0;
}

static uint32_t nbtp_word(const stm32g474_fdcan_phase_timing* t) {
  return ((uint32_t)(t->sjw - 1u) << STM32G474_FDCAN_NBTP_NSJW_SHIFT) |
         ((uint32_t)(t->prescaler - 1u) << STM32G474_FDCAN_NBTP_NBRP_SHIFT) |
         ((uint32_t)(t->seg1 - 1u) << STM32G474_FDCAN_NBTP_NTSEG1_SHIFT) |
         ((uint32_t)(t->seg2 - 1u) << STM32G474_FDCAN_NBTP_NTSEG2_SHIFT);
}

static uint32_t dbtp_word(const stm32g474_fdcan_phase_timing* t, bool tdc) {
  return (tdc ? STM32G474_FDCAN_DBTP_TDC : 0u) |
         ((uint32_t)(t->prescaler - 1u) << STM32G474_FDCAN_DBTP_DBRP_SHIFT) |
         ((uint32_t)(t->seg1 - 1u) << STM32G474_FDCAN_DBTP_DTSEG1_SHIFT) |
         ((uint32_t)(t->seg2 - 1u) << STM32G474_FDCAN_DBTP_DTSEG2_SHIFT) |
         ((uint32_t)(t->sjw - 1u) << STM32G474_FDCAN_DBTP_DSJW_SHIFT);
}

int32_t stm32g474_fdcan_timing_compute(uint32_t kernel_hz, uint32_t nominal_bitrate, uint32_t data_bitrate,
                                       bool fd, stm32g474_fdcan_timing* out) {
  if (out == 0 || kernel_hz == 0u || nominal_bitrate == 0u || nominal_bitrate > NOMINAL_BITRATE_MAX)
    return STM32G474_FDCAN_TIMING_ERR_ARGUMENT;
  if (fd && data_bitrate < nominal_bitrate) return STM32G474_FDCAN_TIMING_ERR_ARGUMENT;

  stm32g474_fdcan_timing t = {0};
  if (!find_phase(kernel_hz, nominal_bitrate, &kNominal, &t.nominal))
    return STM32G474_FDCAN_TIMING_ERR_NOMINAL_UNREACHABLE;
  t.nbtp = nbtp_word(&t.nominal);
  t.dbtp = STM32G474_FDCAN_DBTP_RESET;
  if (fd) {
    if (!find_phase(kernel_hz, data_bitrate, &kData, &t.data)) return STM32G474_FDCAN_TIMING_ERR_DATA_UNREACHABLE;
    t.fd = true;
    if (data_bitrate > STM32G474_FDCAN_TDC_ABOVE_BITRATE) {
      if (t.data.prescaler <= STM32G474_FDCAN_TDC_PRESCALER_MAX) {
        /* At most (1 + 32) * 2 = 66 mtq: within TDCO's 0..127. */
        t.tdc = true;
        t.tdc_offset = (uint8_t)((1u + t.data.seg1) * t.data.prescaler);
        t.tdcr = (uint32_t)t.tdc_offset << STM32G474_FDCAN_TDCR_TDCO_SHIFT;
      } else {
        t.tdc_unavailable = true;
      }
    }
    t.dbtp = dbtp_word(&t.data, t.tdc);
  }
  *out = t;
  return STM32G474_FDCAN_TIMING_OK;
}

bool stm32g474_fdcan_timing_fd_ok(const stm32g474_fdcan_timing* timing) {
  return timing != 0 && timing->fd && !timing->tdc_unavailable;
}
