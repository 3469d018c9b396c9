#include "stm32g474/hardware.h"
#include "stm32g474/regs.h"

static void pin_mode(const stm32g474_pin* pin, uint32_t mode) {
  const uint32_t shift = 2u * pin->pin;
  GPIO_MODER(pin->port) = (GPIO_MODER(pin->port) & ~(3u << shift)) | (mode << shift);
}

static void pin_alternate(const stm32g474_pin* pin) {
  const uint32_t shift = 4u * (pin->pin & 7u);
  GPIO_AFR(pin->port, pin->pin) = (GPIO_AFR(pin->port, pin->pin) & ~(0xFu << shift)) | ((uint32_t)pin->alternate << shift);
  GPIO_OSPEEDR(pin->port) |= 3u << (2u * pin->pin); /* very high: 5 Mbit/s edges */
  pin_mode(pin, GPIO_MODE_ALTERNATE);
}

void stm32g474_led_set(const stm32g474_board_config* board, bool on) {
  const uint32_t bit = 1u << board->fault_led.pin;
  GPIO_BSRR(board->fault_led.port) = (on == board->fault_led_active_high) ? bit : bit << 16;
}

void stm32g474_gpio_start(const stm32g474_board_config* board) {
  RCC_AHB2ENR |= RCC_AHB2ENR_GPIOAEN | RCC_AHB2ENR_GPIOBEN;
  (void)RCC_AHB2ENR; /* the clock is on before the first access (RM0440 §7.2.17) */
  stm32g474_led_set(board, false);
  pin_mode(&board->fault_led, GPIO_MODE_OUTPUT);
  for (uint32_t i = 0; i < STM32G474_FDCAN_COUNT; ++i) {
    pin_alternate(&board->can_tx[i]);
    pin_alternate(&board->can_rx[i]);
  }
}
