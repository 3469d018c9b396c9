/* The STM32G474 FDCAN message RAM: its fixed layout, the filter elements,
 * RXGFC, and the TX buffer / RX FIFO elements to and from hycol_can_frame.
 *
 * Unlike other M_CAN parts, the G4 has no start-address or size registers:
 * each instance owns a fixed 0x350-byte area of SRAMCAN (RM0440 §44.3.3,
 * "Message RAM"), FDCAN1 at 0x4000A400, FDCAN2 at +0x350, FDCAN3 at +0x6A0:
 *
 *   section           at     elements  words each  bytes
 *   11-bit filters    0x000  28        1           0x070
 *   29-bit filters    0x070   8        2           0x040
 *   RX FIFO 0         0x0B0   3        18          0x0D8
 *   RX FIFO 1         0x188   3        18          0x0D8
 *   TX event FIFO     0x260   3        2           0x018
 *   TX buffers        0x278   3        18          0x0D8   (end 0x350)
 *
 * RX and TX elements hold 2 header words and 64 data bytes (16 words),
 * byte 0 in bits 7:0 of the first data word. Message RAM is accessed a word
 * at a time. Elements (RM0440 §44.3.3, the element tables):
 *   T0/R0: ESI 31, XTD 30, RTR 29, ID 28:0 (an 11-bit id in 28:18)
 *   T1:    MM 31:24, EFC 23, FDF 21, BRS 20, DLC 19:16
 *   R1:    ANMF 31, FIDX 30:24, FDF 21, BRS 20, DLC 19:16, RXTS 15:0
 *   11-bit filter S0: SFT 31:30, SFEC 29:27, SFID1 26:16, SFID2 10:0
 *   29-bit filter F0: EFEC 31:29, EFID1 28:0; F1: EFT 31:30, EFID2 28:0
 *
 * Conventions as in hycol/can: a function returns 0 (or a non-negative
 * value it documents) or a negative STM32G474_FDCAN_RAM_ERR_*, and on an
 * error leaves every output untouched: a refused frame writes nothing into
 * a TX element, so no half-written element can be requested by mistake. */
#ifndef STM32G474_FDCAN_MESSAGE_RAM_H
#define STM32G474_FDCAN_MESSAGE_RAM_H

#include <stdbool.h>
#include <stdint.h>

#include "hycol/can/frame.h"

#ifdef __cplusplus
extern "C" {
#endif

#define STM32G474_FDCAN_RAM_OK 0
#define STM32G474_FDCAN_RAM_ERR_ARGUMENT (-10) /* null pointer, unknown section, filter type or action */
#define STM32G474_FDCAN_RAM_ERR_INDEX (-11)    /* element index beyond its section, list size beyond 28 / 8 */
#define STM32G474_FDCAN_RAM_ERR_ID (-12)       /* id beyond 11 bits (29 with HYCOL_CAN_EXTENDED) */
#define STM32G474_FDCAN_RAM_ERR_LENGTH (-13)   /* not an FD length, or more than 8 bytes in a classic frame */
#define STM32G474_FDCAN_RAM_ERR_FLAGS (-14)    /* unknown flag bits, or BRS without FD */
#define STM32G474_FDCAN_RAM_ERR_REMOTE (-15)   /* received element is a remote frame (RTR), which hycol_can_frame cannot hold */

/* Layout, bytes from an instance's message RAM base. */
#define STM32G474_FDCAN_RAM_BYTES 0x350u
#define STM32G474_FDCAN_RAM_WORDS (STM32G474_FDCAN_RAM_BYTES / 4u)
#define STM32G474_FDCAN_RAM_STD_FILTER_COUNT 28u
#define STM32G474_FDCAN_RAM_EXT_FILTER_COUNT 8u
#define STM32G474_FDCAN_RAM_FIFO_ELEMENTS 3u   /* each RX FIFO, the TX event FIFO and the TX FIFO */
#define STM32G474_FDCAN_RAM_FRAME_ELEMENT_WORDS 18u
#define STM32G474_FDCAN_RAM_FRAME_DATA_WORD 2u /* first data word of an RX / TX element */

/* The instance's message RAM address. */
#define STM32G474_FDCAN_RAM_BASE(instance_index) (0x4000A400u + (instance_index) * STM32G474_FDCAN_RAM_BYTES)

typedef enum {
  STM32G474_FDCAN_RAM_STD_FILTERS = 0,
  STM32G474_FDCAN_RAM_EXT_FILTERS = 1,
  STM32G474_FDCAN_RAM_RX_FIFO0 = 2,
  STM32G474_FDCAN_RAM_RX_FIFO1 = 3,
  STM32G474_FDCAN_RAM_TX_EVENTS = 4,
  STM32G474_FDCAN_RAM_TX_BUFFERS = 5
} stm32g474_fdcan_ram_section;

/* Byte offset of element `index` of `section` from the instance's base,
 * or STM32G474_FDCAN_RAM_ERR_ARGUMENT / _ERR_INDEX. */
int32_t stm32g474_fdcan_ram_offset(stm32g474_fdcan_ram_section section, uint32_t index);

/* Filter element type: SFT / EFT. (Their value 3 differs between the two,
 * "disabled" and "range without XIDAM": not offered; an element is turned
 * off by its action.) */
typedef enum {
  STM32G474_FDCAN_FILTER_RANGE = 0,  /* id1 <= id <= id2 (29-bit: after XIDAM) */
  STM32G474_FDCAN_FILTER_DUAL = 1,   /* id == id1 or id == id2 */
  STM32G474_FDCAN_FILTER_CLASSIC = 2 /* (id & id2) == (id1 & id2): id2 is the mask */
} stm32g474_fdcan_filter_type;

/* Filter element configuration: SFEC / EFEC (no priority events here). */
typedef enum {
  STM32G474_FDCAN_FILTER_DISABLE = 0,
  STM32G474_FDCAN_FILTER_TO_FIFO0 = 1,
  STM32G474_FDCAN_FILTER_TO_FIFO1 = 2,
  STM32G474_FDCAN_FILTER_REJECT = 3
} stm32g474_fdcan_filter_action;

/* An 11-bit filter element (ids 0..0x7FF) into *word. 0 or an error. */
int32_t stm32g474_fdcan_std_filter_encode(stm32g474_fdcan_filter_type type, stm32g474_fdcan_filter_action action,
                                          uint32_t id1, uint32_t id2, uint32_t* word);
/* A 29-bit filter element (ids 0..0x1FFFFFFF) into words[0] (F0), words[1]
 * (F1). 0 or an error. */
int32_t stm32g474_fdcan_ext_filter_encode(stm32g474_fdcan_filter_type type, stm32g474_fdcan_filter_action action,
                                          uint32_t id1, uint32_t id2, uint32_t words[2]);

/* What RXGFC does with frames no filter matched (ANFS / ANFE). */
typedef enum {
  STM32G474_FDCAN_NONMATCHING_TO_FIFO0 = 0,
  STM32G474_FDCAN_NONMATCHING_TO_FIFO1 = 1,
  STM32G474_FDCAN_NONMATCHING_REJECT = 2
} stm32g474_fdcan_nonmatching;

/* The RXGFC word: list sizes (0..28 11-bit, 0..8 29-bit filters), the
 * non-matching policies, remote frames rejected or not, both FIFOs in
 * blocking mode (a full FIFO drops the newest frame and flags it lost, so
 * the loss is counted rather than silently replacing an unread frame).
 * 0 and *word, or an error. */
int32_t stm32g474_fdcan_rxgfc_encode(uint32_t std_filters, uint32_t ext_filters, stm32g474_fdcan_nonmatching std_policy,
                                     stm32g474_fdcan_nonmatching ext_policy, bool reject_remote, uint32_t* word);

/* DLC of an FD payload length (0..8, 12, 16, 20, 24, 32, 48, 64), or
 * STM32G474_FDCAN_RAM_ERR_LENGTH. */
int32_t stm32g474_fdcan_dlc_from_len(uint32_t len);
/* Payload length of a DLC (0..15): FD frames map 9..15 to 12..64, classic
 * frames carry 8 bytes for any DLC above 8. 0 for dlc > 15. */
uint8_t stm32g474_fdcan_len_from_dlc(uint32_t dlc, bool fd);

/* Whether the FDCAN can send `frame`: flags known (BRS only with FD), id
 * within 11 or 29 bits, length an FD length, at most 8 without FD. Its DLC
 * (0..15), or an error. */
int32_t stm32g474_fdcan_frame_check(const hycol_can_frame* frame);

/* Writes `frame` as a TX buffer element (T0, T1, then the data words the
 * length needs) at `element` (18 words). Data frames only; ESI 0 (the
 * controller sets it when error passive), no TX event (EFC 0, MM 0).
 * 0, or an error with nothing written. */
int32_t stm32g474_fdcan_tx_element_encode(const hycol_can_frame* frame, volatile uint32_t* element);

/* Header fields of a received element that hycol_can_frame does not carry. */
typedef struct {
  uint16_t timestamp;    /* RXTS (0 unless TSCC enables the counter) */
  uint8_t filter_index;  /* FIDX, meaningless when non_matching */
  bool non_matching;     /* ANMF: accepted by the RXGFC policy, not a filter */
  bool error_passive;    /* ESI: the sender was error passive */
} stm32g474_fdcan_rx_meta;

/* Reads the RX FIFO element at `element` into *frame (and *meta when not
 * null). 0, STM32G474_FDCAN_RAM_ERR_REMOTE for a remote frame (outputs
 * untouched), or STM32G474_FDCAN_RAM_ERR_ARGUMENT. */
int32_t stm32g474_fdcan_rx_element_decode(const volatile uint32_t* element, hycol_can_frame* frame,
                                          stm32g474_fdcan_rx_meta* meta);

#ifdef __cplusplus
}
#endif

#endif /* STM32G474_FDCAN_MESSAGE_RAM_H */
