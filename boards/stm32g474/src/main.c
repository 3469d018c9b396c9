/* The STM32G474 image: the clock tree, the buses, the watchdog, and the
 * gateway's tick in TIM6's interrupt at 10 kHz. The robot's model and
 * gateway configuration are the generated ones this image is built for
 * (HYCOL_IMAGE_*, boards/stm32g474/CMakeLists.txt). */
#include <stdbool.h>
#include <stdint.h>

#include HYCOL_IMAGE_HEADER
#include "hycol/loop/gateway.h"
#include "stm32g474/can_board.h"
#include "stm32g474/hardware.h"
#include "stm32g474/regs.h"

/* The watchdog: generous while the clock tree starts (the crystal may take
 * ~20 ms), then five ms without a tick resets the board: fifty missed
 * ticks, well inside the drives' own timeouts (moteus: four reply
 * timeouts). */
#define WATCHDOG_START_MS 200u
#define WATCHDOG_TIMEOUT_MS 5u
/* The LED (docs/flashing.md): a 1 Hz heartbeat while ARMED, steady on while
 * not armed, 5 Hz when an FD bus was refused on the HSI16 fallback. A LED
 * that stops changing while armed is a stopped loop. */
#define HEARTBEAT_TOGGLE_TICKS 5000u
#define FALLBACK_TOGGLE_TICKS 1000u

static hycol_gateway gateway;
static stm32g474_can_board can;
static hycol_board board;
static uint32_t led_ticks;
static bool led_on;

/* The watchdog resets the board from here (docs/flashing.md). */
static void halt_with_fault(void) {
  stm32g474_led_set(&stm32g474_board, true);
  for (;;) {
  }
}

int main(void) {
  stm32g474_watchdog_start(WATCHDOG_START_MS);
  stm32g474_clock_plan clock;
  stm32g474_gpio_start(&stm32g474_board);
  stm32g474_led_set(&stm32g474_board, true);
  if (stm32g474_clock_start(stm32g474_board.hse_hz, &clock) != STM32G474_CLOCK_OK) halt_with_fault();
  (void)stm32g474_reset_was_watchdog();
  if (hycol_gw_init(&gateway, &HYCOL_IMAGE_CONFIG, &HYCOL_IMAGE_MODEL) != 0) halt_with_fault();
  if (HYCOL_IMAGE_CONFIG.bus_count > STM32G474_FDCAN_COUNT) halt_with_fault();
  (void)stm32g474_can_board_start(&can, &stm32g474_board, &HYCOL_IMAGE_CONFIG, &clock);
  board = stm32g474_can_board_interface(&can);
  stm32g474_watchdog_start(WATCHDOG_TIMEOUT_MS);
  stm32g474_timers_start(clock.sysclk_hz, HYCOL_IMAGE_CONFIG.tick_us);
  for (;;) __asm__ volatile("wfi");
}

/* The loop's tick, from CCM SRAM like the code it calls. A tick that
 * overruns the next one is seen by the gateway as a deadline miss. */
__attribute__((section(".ccmram"))) void TIM6_DAC_IRQHandler(void);
__attribute__((section(".ccmram"))) void TIM6_DAC_IRQHandler(void) {
  TIM_SR(TIM6_BASE) = 0u; /* UIF is cleared by writing 0 */
  hycol_gw_tick(&gateway, &board);
  stm32g474_can_board_poll(&can);
  const uint32_t toggle = can.fd_refused ? FALLBACK_TOGGLE_TICKS : HEARTBEAT_TOGGLE_TICKS;
  if (!can.fd_refused && can.not_armed) {
    led_ticks = 0u;
    if (!led_on) {
      led_on = true;
      stm32g474_led_set(&stm32g474_board, true);
    }
  } else if (++led_ticks >= toggle) {
    led_ticks = 0u;
    led_on = !led_on;
    stm32g474_led_set(&stm32g474_board, led_on);
  }
}
