/* The board's hardware bring-up, one function per peripheral (src/clock.c,
 * src/gpio.c, src/timers.c, src/watchdog.c). Only the image's files include
 * this; the portable logic (clock_tree, fdcan_*) never touches a register
 * address of its own. */
#ifndef STM32G474_HARDWARE_H
#define STM32G474_HARDWARE_H

#include <stdbool.h>
#include <stdint.h>

#include "stm32g474/board_config.h"
#include "stm32g474/clock_tree.h"

/* The clock tree to 170 MHz, the FDCAN kernel clock on PLL "Q" at 170 MHz:
 * from the crystal when it starts within its bounded wait, else from the
 * HSI16 (plan->source says which). 0, or a negative STM32G474_CLOCK_ERR_*
 * when the PLL does not lock (the core then still runs on HSI16). */
int32_t stm32g474_clock_start(uint32_t hse_hz, stm32g474_clock_plan* plan);

/* GPIO: clocks for ports A and B, the LED as a push-pull output (off), and
 * the FDCAN pins in their alternate function. */
void stm32g474_gpio_start(const stm32g474_board_config* board);
void stm32g474_led_set(const stm32g474_board_config* board, bool on);

/* TIM2 free-running at 1 MHz (the 32-bit microsecond clock) and TIM6's
 * update interrupt at 1 / tick_us (TIM6_DAC_IRQHandler runs the loop). */
void stm32g474_timers_start(uint32_t timer_clock_hz, uint32_t tick_us);
uint32_t stm32g474_micros32(void);

/* The independent watchdog on the 32 kHz LSI: reset unless kicked within
 * timeout_ms. Once started it cannot be stopped (RM0440 §42.3). */
void stm32g474_watchdog_start(uint32_t timeout_ms);
void stm32g474_watchdog_kick(void);
bool stm32g474_reset_was_watchdog(void); /* read and cleared at start-up */

#endif /* STM32G474_HARDWARE_H */
