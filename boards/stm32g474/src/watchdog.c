#include "stm32g474/hardware.h"
#include "stm32g474/regs.h"

/* LSI 32 kHz / 4 (PR 0, the shortest): one count per 125 µs. */
#define IWDG_COUNTS_PER_MS 8u
#define IWDG_RELOAD_MAX 0xFFFu
#define IWDG_POLLS 100000u

bool stm32g474_reset_was_watchdog(void) {
  const bool watchdog = (RCC_CSR & RCC_CSR_IWDGRSTF) != 0u;
  RCC_CSR |= RCC_CSR_RMVF;
  return watchdog;
}

void stm32g474_watchdog_start(uint32_t timeout_ms) {
  uint32_t reload = timeout_ms * IWDG_COUNTS_PER_MS;
  if (reload == 0u) reload = 1u;
  if (reload > IWDG_RELOAD_MAX + 1u) reload = IWDG_RELOAD_MAX + 1u;
  IWDG_KR = IWDG_KEY_START; /* starts the LSI too */
  IWDG_KR = IWDG_KEY_UNLOCK;
  IWDG_PR = 0u;
  IWDG_RLR = reload - 1u;
  for (uint32_t i = 0; i < IWDG_POLLS && (IWDG_SR & IWDG_SR_BUSY) != 0u; ++i) {
  }
  IWDG_KR = IWDG_KEY_REFRESH;
}

void stm32g474_watchdog_kick(void) { IWDG_KR = IWDG_KEY_REFRESH; }
