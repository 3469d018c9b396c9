#include "stm32g474/fdcan.h"

#include "stm32g474/fdcan_regs.h"

#define REG(can, offset) ((can)->regs[STM32G474_FDCAN_WORD(offset)])

#define STD_FILTER_WORDS STM32G474_FDCAN_RAM_STD_FILTER_COUNT
#define EXT_FILTER_WORDS (2u * STM32G474_FDCAN_RAM_EXT_FILTER_COUNT)

/* Filter elements worked out before the hardware is touched. */
typedef struct {
  uint32_t std_words[STD_FILTER_WORDS];
  uint32_t ext_words[EXT_FILTER_WORDS];
  uint32_t std_count;
  uint32_t ext_count;
  uint32_t rxgfc;
} filter_setup;

static int32_t prepare_filters(const stm32g474_fdcan_filter* filters, uint8_t count, filter_setup* out) {
  out->std_count = 0u;
  out->ext_count = 0u;
  for (uint32_t i = 0u; i < count; ++i) {
    const stm32g474_fdcan_filter* f = &filters[i];
    if (f->fifo > 1u) return STM32G474_FDCAN_ERR_FILTERS;
    const stm32g474_fdcan_filter_action action =
        f->fifo == 0u ? STM32G474_FDCAN_FILTER_TO_FIFO0 : STM32G474_FDCAN_FILTER_TO_FIFO1;
    int32_t rc;
    if (f->extended) {
      if (out->ext_count >= STM32G474_FDCAN_RAM_EXT_FILTER_COUNT) return STM32G474_FDCAN_ERR_FILTERS;
      rc = stm32g474_fdcan_ext_filter_encode(STM32G474_FDCAN_FILTER_CLASSIC, action, f->id, f->mask,
                                             &out->ext_words[2u * out->ext_count]);
      out->ext_count++;
    } else {
      if (out->std_count >= STM32G474_FDCAN_RAM_STD_FILTER_COUNT) return STM32G474_FDCAN_ERR_FILTERS;
      rc = stm32g474_fdcan_std_filter_encode(STM32G474_FDCAN_FILTER_CLASSIC, action, f->id, f->mask,
                                             &out->std_words[out->std_count]);
      out->std_count++;
    }
    if (rc < 0) return rc;
  }
  /* With a filter list the gateway knows every id it expects; anything
   * else is noise it should not spend FIFO space on. */
  const stm32g474_fdcan_nonmatching policy =
      count == 0u ? STM32G474_FDCAN_NONMATCHING_TO_FIFO0 : STM32G474_FDCAN_NONMATCHING_REJECT;
  return stm32g474_fdcan_rxgfc_encode(out->std_count, out->ext_count, policy, policy, true, &out->rxgfc);
}

/* The INIT bit crosses from the register clock into the kernel clock
 * domain: a written value reads back after a few kernel clocks, or never
 * when that clock is off. */
static int wait_init(const stm32g474_fdcan* can, bool set) {
  for (uint32_t i = 0u; i < STM32G474_FDCAN_INIT_WAIT_READS; ++i) {
    if (((REG(can, STM32G474_FDCAN_CCCR) & STM32G474_FDCAN_CCCR_INIT) != 0u) == set) return 1;
  }
  return 0;
}

/* Word `word` of element `index`; prepare_filters bounded the indexes. */
static void write_ram(volatile uint32_t* ram, stm32g474_fdcan_ram_section section, uint32_t index, uint32_t word,
                      uint32_t value) {
  const int32_t offset = stm32g474_fdcan_ram_offset(section, index);
  if (offset >= 0) ram[(uint32_t)offset / 4u + word] = value;
}

int32_t stm32g474_fdcan_init(stm32g474_fdcan* can, volatile uint32_t* regs, volatile uint32_t* message_ram,
                             uint32_t kernel_hz, uint32_t bitrate, uint32_t data_bitrate, bool fd,
                             const stm32g474_fdcan_filter* filters, uint8_t filter_count) {
  if (can == 0 || regs == 0 || message_ram == 0 || (filters == 0 && filter_count != 0u))
    return STM32G474_FDCAN_ERR_ARGUMENT;
  stm32g474_fdcan_timing timing;
  const int32_t timing_rc = stm32g474_fdcan_timing_compute(kernel_hz, bitrate, data_bitrate, fd, &timing);
  if (timing_rc < 0) return timing_rc;
  filter_setup setup;
  const int32_t filter_rc = prepare_filters(filters, filter_count, &setup);
  if (filter_rc < 0) return filter_rc;

  can->regs = regs;
  can->message_ram = message_ram;
  can->timing = timing;
  can->counters = (stm32g474_fdcan_counters){0};
  can->running = false;
  can->recovering = false;
  can->next_rx_fifo = 0u;

  /* A plain write: also clears a clock-stop request (CSR) and any test or
   * monitoring mode left by earlier firmware. */
  REG(can, STM32G474_FDCAN_CCCR) = STM32G474_FDCAN_CCCR_INIT;
  if (!wait_init(can, true)) return STM32G474_FDCAN_ERR_INIT_TIMEOUT;
  REG(can, STM32G474_FDCAN_CCCR) = STM32G474_FDCAN_CCCR_INIT | STM32G474_FDCAN_CCCR_CCE;

  for (uint32_t w = 0u; w < STM32G474_FDCAN_RAM_WORDS; ++w) message_ram[w] = 0u;
  for (uint32_t i = 0u; i < setup.std_count; ++i)
    write_ram(message_ram, STM32G474_FDCAN_RAM_STD_FILTERS, i, 0u, setup.std_words[i]);
  for (uint32_t i = 0u; i < setup.ext_count; ++i) {
    write_ram(message_ram, STM32G474_FDCAN_RAM_EXT_FILTERS, i, 0u, setup.ext_words[2u * i]);
    write_ram(message_ram, STM32G474_FDCAN_RAM_EXT_FILTERS, i, 1u, setup.ext_words[2u * i + 1u]);
  }

  REG(can, STM32G474_FDCAN_NBTP) = timing.nbtp;
  REG(can, STM32G474_FDCAN_DBTP) = timing.dbtp;
  REG(can, STM32G474_FDCAN_TDCR) = timing.tdcr;
  REG(can, STM32G474_FDCAN_TXBC) = 0u; /* TFQM 0: FIFO */
  REG(can, STM32G474_FDCAN_RXGFC) = setup.rxgfc;
  REG(can, STM32G474_FDCAN_XIDAM) = STM32G474_FDCAN_XIDAM_ALL;
  REG(can, STM32G474_FDCAN_IE) = 0u; /* polled */
  REG(can, STM32G474_FDCAN_ILS) = 0u;
  REG(can, STM32G474_FDCAN_ILE) = 0u;
  REG(can, STM32G474_FDCAN_IR) = STM32G474_FDCAN_IR_ALL; /* flags of a previous run */

  const uint32_t mode = fd ? (STM32G474_FDCAN_CCCR_FDOE | STM32G474_FDCAN_CCCR_BRSE) : 0u;
  REG(can, STM32G474_FDCAN_CCCR) = STM32G474_FDCAN_CCCR_INIT | STM32G474_FDCAN_CCCR_CCE | mode;
  REG(can, STM32G474_FDCAN_CCCR) = mode; /* leaving INIT clears CCE as well */
  if (!wait_init(can, false)) return STM32G474_FDCAN_ERR_INIT_TIMEOUT;
  can->running = true;
  return STM32G474_FDCAN_OK;
}

int32_t stm32g474_fdcan_send(stm32g474_fdcan* can, const hycol_can_frame* frame) {
  if (can == 0 || frame == 0) return STM32G474_FDCAN_ERR_ARGUMENT;
  /* INIT: bus-off since the last poll; recovering: waiting to rejoin, a
   * frame queued now would leave late. */
  if (!can->running || can->recovering || (REG(can, STM32G474_FDCAN_CCCR) & STM32G474_FDCAN_CCCR_INIT) != 0u)
    return STM32G474_FDCAN_ERR_OFFLINE;
  const int32_t check = stm32g474_fdcan_frame_check(frame);
  if (check < 0) return check;
  if ((frame->flags & (uint32_t)HYCOL_CAN_FD) != 0u && !can->timing.fd) return STM32G474_FDCAN_ERR_NOT_FD;

  const uint32_t status = REG(can, STM32G474_FDCAN_TXFQS);
  if ((status & STM32G474_FDCAN_TXFQS_TFQF) != 0u) {
    can->counters.tx_full++;
    return STM32G474_FDCAN_ERR_BUSY;
  }
  const uint32_t put = (status >> STM32G474_FDCAN_TXFQS_PUT_SHIFT) & STM32G474_FDCAN_TXFQS_INDEX_MASK;
  const int32_t offset = stm32g474_fdcan_ram_offset(STM32G474_FDCAN_RAM_TX_BUFFERS, put);
  if (offset < 0) return STM32G474_FDCAN_ERR_HARDWARE;
  const int32_t rc = stm32g474_fdcan_tx_element_encode(frame, &can->message_ram[(uint32_t)offset / 4u]);
  if (rc < 0) return rc;
  REG(can, STM32G474_FDCAN_TXBAR) = 1u << put;
  can->counters.frames_sent++;
  return STM32G474_FDCAN_OK;
}

typedef struct {
  uint32_t status;      /* RXFnS */
  uint32_t acknowledge; /* RXFnA */
  stm32g474_fdcan_ram_section section;
} rx_fifo;

static const rx_fifo kFifos[2] = {
    {STM32G474_FDCAN_RXF0S, STM32G474_FDCAN_RXF0A, STM32G474_FDCAN_RAM_RX_FIFO0},
    {STM32G474_FDCAN_RXF1S, STM32G474_FDCAN_RXF1A, STM32G474_FDCAN_RAM_RX_FIFO1},
};

/* Counts the FIFO flags and clears only those (IR is write-1-to-clear). */
static void account_rx_flags(stm32g474_fdcan* can) {
  const uint32_t kLost = STM32G474_FDCAN_IR_RF0L | STM32G474_FDCAN_IR_RF1L;
  const uint32_t kFull = STM32G474_FDCAN_IR_RF0F | STM32G474_FDCAN_IR_RF1F;
  const uint32_t flags = REG(can, STM32G474_FDCAN_IR) & (kLost | kFull);
  if (flags == 0u) return;
  if ((flags & STM32G474_FDCAN_IR_RF0L) != 0u) can->counters.rx_lost++;
  if ((flags & STM32G474_FDCAN_IR_RF1L) != 0u) can->counters.rx_lost++;
  if ((flags & STM32G474_FDCAN_IR_RF0F) != 0u) can->counters.rx_fifo_full++;
  if ((flags & STM32G474_FDCAN_IR_RF1F) != 0u) can->counters.rx_fifo_full++;
  REG(can, STM32G474_FDCAN_IR) = flags;
}

/* One FIFO: its elements from the get index on, as many as the fill level
 * read once says, each acknowledged as soon as it is read (which frees it
 * and every older one). Remote frames are skipped. 1, 0, or an error. */
static int32_t receive_from(stm32g474_fdcan* can, const rx_fifo* fifo, hycol_can_frame* frame) {
  const uint32_t status = REG(can, fifo->status);
  const uint32_t fill = status & STM32G474_FDCAN_RXFS_FILL_MASK;
  const uint32_t get = (status >> STM32G474_FDCAN_RXFS_GET_SHIFT) & STM32G474_FDCAN_RXFS_INDEX_MASK;
  if (fill == 0u) return 0;
  if (fill > STM32G474_FDCAN_RAM_FIFO_ELEMENTS || get >= STM32G474_FDCAN_RAM_FIFO_ELEMENTS)
    return STM32G474_FDCAN_ERR_HARDWARE;
  for (uint32_t n = 0u; n < fill; ++n) {
    const uint32_t index = (get + n) % STM32G474_FDCAN_RAM_FIFO_ELEMENTS;
    const int32_t offset = stm32g474_fdcan_ram_offset(fifo->section, index);
    if (offset < 0) return STM32G474_FDCAN_ERR_HARDWARE;
    const int32_t rc = stm32g474_fdcan_rx_element_decode(&can->message_ram[(uint32_t)offset / 4u], frame, 0);
    REG(can, fifo->acknowledge) = index;
    if (rc == STM32G474_FDCAN_RAM_ERR_REMOTE) {
      can->counters.rx_remote++;
      continue;
    }
    if (rc < 0) return rc;
    can->counters.frames_received++;
    return 1;
  }
  return 0;
}

int32_t stm32g474_fdcan_receive(stm32g474_fdcan* can, hycol_can_frame* frame) {
  if (can == 0 || frame == 0) return STM32G474_FDCAN_ERR_ARGUMENT;
  if (!can->running) return STM32G474_FDCAN_ERR_OFFLINE;
  account_rx_flags(can);
  for (uint32_t k = 0u; k < 2u; ++k) {
    const uint32_t fifo = (can->next_rx_fifo + k) & 1u;
    const int32_t rc = receive_from(can, &kFifos[fifo], frame);
    if (rc != 0) {
      /* Served one: the other FIFO goes first next time, so a busy FIFO
       * cannot starve the other. */
      if (rc > 0) can->next_rx_fifo = (uint8_t)(fifo ^ 1u);
      return rc;
    }
  }
  return 0;
}

/* LEC / DLEC 1..6 name an error; 0 is none, 7 nothing since the last read. */
static bool error_code(uint32_t code) {
  return code != STM32G474_FDCAN_PSR_LEC_NONE && code != STM32G474_FDCAN_PSR_LEC_NO_CHANGE;
}

void stm32g474_fdcan_poll(stm32g474_fdcan* can) {
  if (can == 0 || !can->running) return;
  stm32g474_fdcan_counters* c = &can->counters;
  const uint32_t ecr = REG(can, STM32G474_FDCAN_ECR); /* reading clears CEL */
  const uint32_t psr = REG(can, STM32G474_FDCAN_PSR); /* reading sets LEC to "no change" */
  const uint32_t cccr = REG(can, STM32G474_FDCAN_CCCR);

  c->last_tec = (uint8_t)(ecr & STM32G474_FDCAN_ECR_TEC_MASK);
  c->last_rec = (uint8_t)((ecr >> STM32G474_FDCAN_ECR_REC_SHIFT) & STM32G474_FDCAN_ECR_REC_MASK);
  c->receive_error_passive = (ecr & STM32G474_FDCAN_ECR_RP) != 0u;
  c->protocol_errors += (ecr >> STM32G474_FDCAN_ECR_CEL_SHIFT) & STM32G474_FDCAN_ECR_CEL_MASK;
  const uint32_t lec = psr & STM32G474_FDCAN_PSR_LEC_MASK;
  if (error_code(lec)) c->last_error_code = (uint8_t)lec;
  const uint32_t dlec = (psr >> STM32G474_FDCAN_PSR_DLEC_SHIFT) & STM32G474_FDCAN_PSR_LEC_MASK;
  if (error_code(dlec)) c->last_data_error_code = (uint8_t)dlec;
  c->error_warning = (psr & STM32G474_FDCAN_PSR_EW) != 0u;
  c->error_passive = (psr & STM32G474_FDCAN_PSR_EP) != 0u;
  c->bus_off = (psr & STM32G474_FDCAN_PSR_BO) != 0u;

  if (c->bus_off && (cccr & STM32G474_FDCAN_CCCR_INIT) != 0u) {
    /* The driver never leaves INIT set while running: the controller set
     * it on entering bus-off. Frames still queued are commands of an
     * earlier tick: cancelled, so none goes out stale after the recovery.
     * Clearing INIT starts the recovery sequence; the other CCCR bits
     * (FDOE, BRSE) stay as they are. */
    c->bus_offs++;
    REG(can, STM32G474_FDCAN_TXBCR) = (1u << STM32G474_FDCAN_RAM_FIFO_ELEMENTS) - 1u;
    REG(can, STM32G474_FDCAN_CCCR) = cccr & ~STM32G474_FDCAN_CCCR_INIT;
    can->recovering = true;
  } else if (!c->bus_off && can->recovering) {
    c->recoveries++;
    can->recovering = false;
  }
}

bool stm32g474_fdcan_fd_ok(const stm32g474_fdcan* can) {
  return can != 0 && can->running && stm32g474_fdcan_timing_fd_ok(&can->timing);
}
