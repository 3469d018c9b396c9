#include "stm32g474/board_config.h"

#ifndef HYCOL_STM32G474_HSE_HZ
#error "HYCOL_STM32G474_HSE_HZ (the crystal's frequency, 0 for none) comes from the build (boards/stm32g474/CMakeLists.txt)"
#endif

enum { PORT_A = 0, PORT_B = 1 };

/* NUCLEO-G474RE: LD2 on PA5 (active high). FDCAN pins as DS12288's
 * alternate-function table gives them: FDCAN1 PA12 TX / PA11 RX (AF9),
 * FDCAN2 PB13 TX / PB12 RX (AF9), FDCAN3 PA15 TX / PA8 RX (AF11). */
const stm32g474_board_config stm32g474_board = {
    .hse_hz = HYCOL_STM32G474_HSE_HZ,
    .fault_led = {.port = PORT_A, .pin = 5, .alternate = 0},
    .fault_led_active_high = true,
    .can_tx = {{.port = PORT_A, .pin = 12, .alternate = 9},
               {.port = PORT_B, .pin = 13, .alternate = 9},
               {.port = PORT_A, .pin = 15, .alternate = 11}},
    .can_rx = {{.port = PORT_A, .pin = 11, .alternate = 9},
               {.port = PORT_B, .pin = 12, .alternate = 9},
               {.port = PORT_A, .pin = 8, .alternate = 11}},
};
