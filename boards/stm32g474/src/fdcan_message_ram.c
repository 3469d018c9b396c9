#include "stm32g474/fdcan_message_ram.h"

#include "stm32g474/fdcan_regs.h"

typedef struct {
  uint32_t start; /* bytes */
  uint32_t count;
  uint32_t words; /* per element */
} section_layout;

/* RM0440 §44.3.3; each start is the previous one plus count * words * 4. */
static const section_layout kLayout[6] = {
    {0x000u, STM32G474_FDCAN_RAM_STD_FILTER_COUNT, 1u},
    {0x070u, STM32G474_FDCAN_RAM_EXT_FILTER_COUNT, 2u},
    {0x0B0u, STM32G474_FDCAN_RAM_FIFO_ELEMENTS, STM32G474_FDCAN_RAM_FRAME_ELEMENT_WORDS},
    {0x188u, STM32G474_FDCAN_RAM_FIFO_ELEMENTS, STM32G474_FDCAN_RAM_FRAME_ELEMENT_WORDS},
    {0x260u, STM32G474_FDCAN_RAM_FIFO_ELEMENTS, 2u},
    {0x278u, STM32G474_FDCAN_RAM_FIFO_ELEMENTS, STM32G474_FDCAN_RAM_FRAME_ELEMENT_WORDS},
};

#define STD_ID_MAX 0x7FFu
#define EXT_ID_MAX 0x1FFFFFFFu
#define KNOWN_FLAGS ((uint32_t)HYCOL_CAN_EXTENDED | (uint32_t)HYCOL_CAN_FD | (uint32_t)HYCOL_CAN_BRS)

/* Element header bits (RM0440 §44.3.3, the element tables). */
#define ELEMENT_ESI (1u << 31)
#define ELEMENT_XTD (1u << 30)
#define ELEMENT_RTR (1u << 29)
#define ELEMENT_STD_ID_SHIFT 18u
#define ELEMENT_ANMF (1u << 31)
#define ELEMENT_FIDX_SHIFT 24u
#define ELEMENT_FIDX_MASK 0x7Fu
#define ELEMENT_FDF (1u << 21)
#define ELEMENT_BRS (1u << 20)
#define ELEMENT_DLC_SHIFT 16u
#define ELEMENT_DLC_MASK 0xFu
#define ELEMENT_RXTS_MASK 0xFFFFu

#define STD_FILTER_SFT_SHIFT 30u
#define STD_FILTER_SFEC_SHIFT 27u
#define STD_FILTER_SFID1_SHIFT 16u
#define EXT_FILTER_EFEC_SHIFT 29u
#define EXT_FILTER_EFT_SHIFT 30u

int32_t stm32g474_fdcan_ram_offset(stm32g474_fdcan_ram_section section, uint32_t index) {
  const uint32_t s = (uint32_t)section;
  if (s >= sizeof kLayout / sizeof kLayout[0]) return STM32G474_FDCAN_RAM_ERR_ARGUMENT;
  if (index >= kLayout[s].count) return STM32G474_FDCAN_RAM_ERR_INDEX;
  return (int32_t)(kLayout[s].start + index * kLayout[s].words * 4u);
}

static int filter_args_ok(stm32g474_fdcan_filter_type type, stm32g474_fdcan_filter_action action) {
  return (uint32_t)type <= (uint32_t)STM32G474_FDCAN_FILTER_CLASSIC &&
         (uint32_t)action <= (uint32_t)STM32G474_FDCAN_FILTER_REJECT;
}

int32_t stm32g474_fdcan_std_filter_encode(stm32g474_fdcan_filter_type type, stm32g474_fdcan_filter_action action,
                                          uint32_t id1, uint32_t id2, uint32_t* word) {
  if (word == 0 || !filter_args_ok(type, action)) return STM32G474_FDCAN_RAM_ERR_ARGUMENT;
  if (id1 > STD_ID_MAX || id2 > STD_ID_MAX) return STM32G474_FDCAN_RAM_ERR_ID;
  *word = ((uint32_t)type << STD_FILTER_SFT_SHIFT) | ((uint32_t)action << STD_FILTER_SFEC_SHIFT) |
          (id1 << STD_FILTER_SFID1_SHIFT) | id2;
  return STM32G474_FDCAN_RAM_OK;
}

int32_t stm32g474_fdcan_ext_filter_encode(stm32g474_fdcan_filter_type type, stm32g474_fdcan_filter_action action,
                                          uint32_t id1, uint32_t id2, uint32_t words[2]) {
  if (words == 0 || !filter_args_ok(type, action)) return STM32G474_FDCAN_RAM_ERR_ARGUMENT;
  if (id1 > EXT_ID_MAX || id2 > EXT_ID_MAX) return STM32G474_FDCAN_RAM_ERR_ID;
  words[0] = ((uint32_t)action << EXT_FILTER_EFEC_SHIFT) | id1;
  words[1] = ((uint32_t)type << EXT_FILTER_EFT_SHIFT) | id2;
  return STM32G474_FDCAN_RAM_OK;
}

int32_t stm32g474_fdcan_rxgfc_encode(uint32_t std_filters, uint32_t ext_filters, stm32g474_fdcan_nonmatching std_policy,
                                     stm32g474_fdcan_nonmatching ext_policy, bool reject_remote, uint32_t* word) {
  if (word == 0 || (uint32_t)std_policy > (uint32_t)STM32G474_FDCAN_NONMATCHING_REJECT ||
      (uint32_t)ext_policy > (uint32_t)STM32G474_FDCAN_NONMATCHING_REJECT)
    return STM32G474_FDCAN_RAM_ERR_ARGUMENT;
  if (std_filters > STM32G474_FDCAN_RAM_STD_FILTER_COUNT || ext_filters > STM32G474_FDCAN_RAM_EXT_FILTER_COUNT)
    return STM32G474_FDCAN_RAM_ERR_INDEX;
  *word = (ext_filters << STM32G474_FDCAN_RXGFC_LSE_SHIFT) | (std_filters << STM32G474_FDCAN_RXGFC_LSS_SHIFT) |
          ((uint32_t)std_policy << STM32G474_FDCAN_RXGFC_ANFS_SHIFT) |
          ((uint32_t)ext_policy << STM32G474_FDCAN_RXGFC_ANFE_SHIFT) |
          (reject_remote ? (STM32G474_FDCAN_RXGFC_RRFS | STM32G474_FDCAN_RXGFC_RRFE) : 0u);
  return STM32G474_FDCAN_RAM_OK;
}

int32_t stm32g474_fdcan_dlc_from_len(uint32_t len) {
  const int32_t dlc = hycol_can_fd_dlc_of_len(len);
  return dlc < 0 ? STM32G474_FDCAN_RAM_ERR_LENGTH : dlc;
}

uint8_t stm32g474_fdcan_len_from_dlc(uint32_t dlc, bool fd) {
  if (dlc > 15u) return 0u;
  if (!fd && dlc > 8u) return 8u;
  return hycol_can_fd_len_of_dlc(dlc);
}

int32_t stm32g474_fdcan_frame_check(const hycol_can_frame* frame) {
  if (frame == 0) return STM32G474_FDCAN_RAM_ERR_ARGUMENT;
  const uint32_t flags = frame->flags;
  const bool extended = (flags & (uint32_t)HYCOL_CAN_EXTENDED) != 0u;
  const bool fd = (flags & (uint32_t)HYCOL_CAN_FD) != 0u;
  const bool brs = (flags & (uint32_t)HYCOL_CAN_BRS) != 0u;
  if ((flags & ~KNOWN_FLAGS) != 0u || (brs && !fd)) return STM32G474_FDCAN_RAM_ERR_FLAGS;
  if (frame->id > (extended ? EXT_ID_MAX : STD_ID_MAX)) return STM32G474_FDCAN_RAM_ERR_ID;
  if (!fd && frame->len > 8u) return STM32G474_FDCAN_RAM_ERR_LENGTH;
  return stm32g474_fdcan_dlc_from_len(frame->len);
}

int32_t stm32g474_fdcan_tx_element_encode(const hycol_can_frame* frame, volatile uint32_t* element) {
  if (frame == 0 || element == 0) return STM32G474_FDCAN_RAM_ERR_ARGUMENT;
  const int32_t dlc = stm32g474_fdcan_frame_check(frame);
  if (dlc < 0) return dlc;
  const bool extended = (frame->flags & (uint32_t)HYCOL_CAN_EXTENDED) != 0u;
  const bool fd = (frame->flags & (uint32_t)HYCOL_CAN_FD) != 0u;
  const bool brs = (frame->flags & (uint32_t)HYCOL_CAN_BRS) != 0u;

  element[0] = extended ? (ELEMENT_XTD | frame->id) : (frame->id << ELEMENT_STD_ID_SHIFT);
  element[1] = (fd ? ELEMENT_FDF : 0u) | (brs ? ELEMENT_BRS : 0u) | ((uint32_t)dlc << ELEMENT_DLC_SHIFT);
  /* Whole words, the unused bytes of the last one zero: a padded FD length
   * sends what the frame holds there, never stale RAM. */
  const uint32_t words = ((uint32_t)frame->len + 3u) / 4u;
  for (uint32_t w = 0u; w < words; ++w) {
    uint32_t value = 0u;
    for (uint32_t b = 0u; b < 4u; ++b) {
      const uint32_t i = w * 4u + b;
      if (i < frame->len) value |= (uint32_t)frame->data[i] << (8u * b);
    }
    element[STM32G474_FDCAN_RAM_FRAME_DATA_WORD + w] = value;
  }
  return STM32G474_FDCAN_RAM_OK;
}

int32_t stm32g474_fdcan_rx_element_decode(const volatile uint32_t* element, hycol_can_frame* frame,
                                          stm32g474_fdcan_rx_meta* meta) {
  if (element == 0 || frame == 0) return STM32G474_FDCAN_RAM_ERR_ARGUMENT;
  const uint32_t r0 = element[0];
  const uint32_t r1 = element[1];
  if ((r0 & ELEMENT_RTR) != 0u) return STM32G474_FDCAN_RAM_ERR_REMOTE;

  const bool extended = (r0 & ELEMENT_XTD) != 0u;
  const bool fd = (r1 & ELEMENT_FDF) != 0u;
  const bool brs = fd && (r1 & ELEMENT_BRS) != 0u;
  frame->id = extended ? (r0 & EXT_ID_MAX) : ((r0 >> ELEMENT_STD_ID_SHIFT) & STD_ID_MAX);
  frame->len = stm32g474_fdcan_len_from_dlc((r1 >> ELEMENT_DLC_SHIFT) & ELEMENT_DLC_MASK, fd);
  frame->flags = (uint8_t)((extended ? (uint32_t)HYCOL_CAN_EXTENDED : 0u) | (fd ? (uint32_t)HYCOL_CAN_FD : 0u) |
                           (brs ? (uint32_t)HYCOL_CAN_BRS : 0u));
  frame->reserved[0] = 0u;
  frame->reserved[1] = 0u;
  /* Bytes past len are zero, not the element's undefined rest: a decoded
   * frame never carries another frame's leftovers. */
  uint32_t value = 0u;
  for (uint32_t i = 0u; i < HYCOL_CAN_MAX_LEN; ++i) {
    if (i % 4u == 0u && i < frame->len) value = element[STM32G474_FDCAN_RAM_FRAME_DATA_WORD + i / 4u];
    frame->data[i] = (uint8_t)(i < frame->len ? (value >> (8u * (i % 4u))) & 0xFFu : 0u);
  }
  if (meta != 0) {
    meta->timestamp = (uint16_t)(r1 & ELEMENT_RXTS_MASK);
    meta->filter_index = (uint8_t)((r1 >> ELEMENT_FIDX_SHIFT) & ELEMENT_FIDX_MASK);
    meta->non_matching = (r1 & ELEMENT_ANMF) != 0u;
    meta->error_passive = (r0 & ELEMENT_ESI) != 0u;
  }
  return STM32G474_FDCAN_RAM_OK;
}
