/* CMSDK APB UART driver for QEMU mps2-an386 / an385 (QEMU
 * hw/char/cmsdk-apb-uart.c, Arm CMSDK TRM): UART0..2 at 0x40004000,
 * 0x40005000, 0x40006000, RX interrupt on NVIC line 2n, TX on 2n+1.
 *
 * Receive: an interrupt per byte into a ring per UART (power-of-two
 * capacity). No byte is ever lost: when a ring is full the interrupt handler
 * leaves the byte in the UART's one-byte buffer, and QEMU holds the rest of
 * the stream back (the chardev's flow control) until qemu_uart_rx_pop() has
 * made room and resumed the UART (counted in qemu_uart_rx_stalls()).
 *
 * Transmit: polled, each byte waiting for TXFULL to clear at most
 * QEMU_UART_TX_SPIN_LIMIT polls (a byte that times out is dropped and
 * counted: qemu_uart_tx_timeouts()). */
#ifndef QEMU_MPS2_GATEWAY_UART_H
#define QEMU_MPS2_GATEWAY_UART_H

#include <stdbool.h>
#include <stdint.h>

#define QEMU_UART_COUNT 3u
#define QEMU_UART_RX_CAPACITY 2048u /* bytes per UART, a power of two */
#define QEMU_UART_TX_SPIN_LIMIT 16000000u
/* The baud divider: QEMU ignores the rate but wants BAUDDIV >= 16. */
#define QEMU_UART_BAUDDIV 16u

/* Every UART: baud divider, TX and RX on, the RX interrupt on in the UART
 * and the NVIC (interrupts themselves stay as they are: PRIMASK). */
void qemu_uart_init(void);

/* Receive side, main context only. */
bool qemu_uart_rx_pending(uint32_t uart); /* a byte in the ring */
bool qemu_uart_rx_pop(uint32_t uart, uint8_t* byte);
uint32_t qemu_uart_rx_stalls(uint32_t uart);

/* Transmit: n bytes; 0, or -1 when a byte timed out (the rest is dropped). */
int32_t qemu_uart_write(uint32_t uart, const char* bytes, uint32_t n);
/* Waits (bounded) until the last byte has left the UART; false on timeout. */
bool qemu_uart_tx_idle(uint32_t uart);
uint32_t qemu_uart_tx_timeouts(uint32_t uart);

/* The interrupt handlers (src/startup.c's weak UARTRXn_Handler). */
void UARTRX0_Handler(void);
void UARTRX1_Handler(void);
void UARTRX2_Handler(void);

#endif /* QEMU_MPS2_GATEWAY_UART_H */
