/* The gateway's hycol_board on the STM32G474's three FDCAN (can_board.h). */
#include "stm32g474/can_board.h"

#include "stm32g474/fdcan_regs.h"
#include "stm32g474/hardware.h"
#include "stm32g474/regs.h"

static const uint32_t kControllerBase[STM32G474_FDCAN_COUNT] = {STM32G474_FDCAN1_BASE, STM32G474_FDCAN2_BASE,
                                                                STM32G474_FDCAN3_BASE};

/* Even identifiers into RX FIFO 0, odd into FIFO 1, standard and extended:
 * six frames may wait between two reads instead of three, whatever the
 * drives' ids. */
static const stm32g474_fdcan_filter kFilters[4] = {
    {.id = 0u, .mask = 1u, .extended = false, .fifo = 0u},
    {.id = 1u, .mask = 1u, .extended = false, .fifo = 1u},
    {.id = 0u, .mask = 1u, .extended = true, .fifo = 0u},
    {.id = 1u, .mask = 1u, .extended = true, .fifo = 1u},
};

uint32_t stm32g474_can_board_start(stm32g474_can_board* can, const stm32g474_board_config* board,
                                   const hycol_gw_config* config, const stm32g474_clock_plan* clock) {
  can->board = board;
  can->bus_count = config->bus_count <= STM32G474_FDCAN_COUNT ? config->bus_count : (uint8_t)STM32G474_FDCAN_COUNT;
  can->fd_refused = false;
  can->not_armed = true;
  can->last_micros = 0u; /* TIM2 starts counting from 0 after the buses (main.c) */
  can->micros_high = 0u;
  RCC_APB1ENR1 |= RCC_APB1ENR1_FDCANEN;
  (void)RCC_APB1ENR1;
  uint32_t online = 0u;
  for (uint32_t i = 0; i < STM32G474_FDCAN_COUNT; ++i) {
    can->online[i] = false;
    can->start_result[i] = STM32G474_CAN_BOARD_BUS_OFFLINE;
    if (i >= can->bus_count) continue;
    const hycol_gw_bus* bus = &config->buses[i];
    const bool fd = bus->fd != 0u;
    if (fd && !stm32g474_clock_fd_capable(clock)) {
      can->fd_refused = true; /* the HSI16 fallback: outside CAN FD's oscillator tolerance */
      continue;
    }
    can->start_result[i] =
        stm32g474_fdcan_init(&can->controller[i], (volatile uint32_t*)(uintptr_t)kControllerBase[i],
                             (volatile uint32_t*)(uintptr_t)STM32G474_FDCAN_RAM_BASE(i), clock->fdcan_kernel_hz,
                             bus->bitrate, bus->data_bitrate, fd, kFilters, 4u);
    if (can->start_result[i] == STM32G474_FDCAN_OK && (!fd || stm32g474_fdcan_fd_ok(&can->controller[i]))) {
      can->online[i] = true;
      ++online;
    }
  }
  return online;
}

void stm32g474_can_board_poll(stm32g474_can_board* can) {
  for (uint32_t i = 0; i < can->bus_count; ++i)
    if (can->online[i]) stm32g474_fdcan_poll(&can->controller[i]);
}

static int32_t board_send(void* context, uint8_t bus, const hycol_can_frame* frame) {
  stm32g474_can_board* can = context;
  if (bus >= can->bus_count || !can->online[bus]) return STM32G474_CAN_BOARD_BUS_OFFLINE;
  const int32_t sent = stm32g474_fdcan_send(&can->controller[bus], frame);
  return sent == STM32G474_FDCAN_ERR_BUSY ? HYCOL_BOARD_BUSY : sent;
}

static int32_t board_receive(void* context, uint8_t bus, hycol_can_frame* frame) {
  stm32g474_can_board* can = context;
  if (bus >= can->bus_count || !can->online[bus]) return STM32G474_CAN_BOARD_BUS_OFFLINE;
  return stm32g474_fdcan_receive(&can->controller[bus], frame);
}

/* TIM2's 32-bit microseconds, extended: the loop reads it every tick, far
 * more often than its 71-minute wrap. */
static uint64_t board_now_us(void* context) {
  stm32g474_can_board* can = context;
  const uint32_t now = stm32g474_micros32();
  if (now < can->last_micros) can->micros_high += 1ull << 32;
  can->last_micros = now;
  return can->micros_high | now;
}

static void board_watchdog_kick(void* context) {
  (void)context;
  stm32g474_watchdog_kick();
}

static void board_fault_output(void* context, bool on) {
  stm32g474_can_board* can = context;
  can->not_armed = on; /* main.c's tick turns it into the LED's pattern */
}

hycol_board stm32g474_can_board_interface(stm32g474_can_board* can) {
  const hycol_board board = {.context = can,
                             .send = board_send,
                             .receive = board_receive,
                             .now_us = board_now_us,
                             .watchdog_kick = board_watchdog_kick,
                             .fault_output = board_fault_output};
  return board;
}
