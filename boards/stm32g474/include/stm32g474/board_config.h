/* What differs between STM32G474 boards: the crystal, the fault LED and the
 * FDCAN pins. One constant, stm32g474_board_config (src/board_config.c),
 * filled from the build's settings (CMake cache HYCOL_STM32G474_HSE_HZ; the
 * pins are NUCLEO-G474RE's with a CAN FD transceiver on each controller,
 * docs/flashing.md). */
#ifndef STM32G474_BOARD_CONFIG_H
#define STM32G474_BOARD_CONFIG_H

#include <stdbool.h>
#include <stdint.h>

#define STM32G474_FDCAN_COUNT 3u

typedef struct {
  uint8_t port;      /* 0 = GPIOA, 1 = GPIOB, ... */
  uint8_t pin;       /* 0..15 */
  uint8_t alternate; /* AF number (RM0440 alternate function tables in the datasheet) */
} stm32g474_pin;

typedef struct {
  uint32_t hse_hz; /* the crystal; 0: none fitted, run on the HSI16 fallback */
  stm32g474_pin fault_led;
  bool fault_led_active_high;
  stm32g474_pin can_tx[STM32G474_FDCAN_COUNT]; /* FDCAN1..3 */
  stm32g474_pin can_rx[STM32G474_FDCAN_COUNT];
} stm32g474_board_config;

extern const stm32g474_board_config stm32g474_board;

#endif /* STM32G474_BOARD_CONFIG_H */
