/* The gateway's hycol_board on the STM32G474: bus i of the gateway's
 * configuration on FDCAN i+1 (the host bus included), the microsecond clock,
 * the watchdog and the fault LED. */
#ifndef STM32G474_CAN_BOARD_H
#define STM32G474_CAN_BOARD_H

#include <stdbool.h>
#include <stdint.h>

#include "hycol/loop/board.h"
#include "hycol/loop/gateway_config.h"
#include "stm32g474/board_config.h"
#include "stm32g474/clock_tree.h"
#include "stm32g474/fdcan.h"

/* A bus that did not start (its timing unreachable, or FD on the HSI16
 * fallback) refuses every frame with this code: the gateway counts it as a
 * send fault and never arms. */
#define STM32G474_CAN_BOARD_BUS_OFFLINE (-200)

typedef struct {
  const stm32g474_board_config* board;
  stm32g474_fdcan controller[STM32G474_FDCAN_COUNT];
  bool online[STM32G474_FDCAN_COUNT];
  int32_t start_result[STM32G474_FDCAN_COUNT]; /* stm32g474_fdcan_init's, or STM32G474_CAN_BOARD_BUS_OFFLINE */
  uint8_t bus_count;
  uint32_t last_micros; /* the 32-bit timer extended to 64 bits on every read */
  uint64_t micros_high;
  bool fd_refused; /* an FD bus left off: the clock is not FD capable */
  bool not_armed;  /* the gateway's fault output: on while not ARMED */
} stm32g474_can_board;

/* Starts every configured bus on its controller. The configuration must
 * have been checked (hycol_gw_init) and have at most STM32G474_FDCAN_COUNT
 * buses. Returns the number of buses online. */
uint32_t stm32g474_can_board_start(stm32g474_can_board* can, const stm32g474_board_config* board,
                                   const hycol_gw_config* config, const stm32g474_clock_plan* clock);

/* Once a tick, after the gateway's: error counters, bus-off and recovery. */
void stm32g474_can_board_poll(stm32g474_can_board* can);

/* The hycol_board whose context is `can`. */
hycol_board stm32g474_can_board_interface(stm32g474_can_board* can);

#endif /* STM32G474_CAN_BOARD_H */
