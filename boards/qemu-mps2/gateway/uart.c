/* CMSDK APB UART driver, see uart.h. */
#include "uart.h"

#define REG32(addr) (*(volatile uint32_t*)(addr))
#define UART_DATA(b) REG32((b) + 0x00u)
#define UART_STATE(b) REG32((b) + 0x04u)
#define UART_CTRL(b) REG32((b) + 0x08u)
#define UART_INTSTATUS(b) REG32((b) + 0x0Cu)
#define UART_BAUDDIV(b) REG32((b) + 0x10u)

#define STATE_TXFULL (1u << 0)
#define STATE_RXFULL (1u << 1)
#define CTRL_TX_EN (1u << 0)
#define CTRL_RX_EN (1u << 1)
#define CTRL_RX_INTEN (1u << 3)
#define INT_RX (1u << 1)

#define NVIC_ISER0 REG32(0xE000E100u)
#define NVIC_ICPR0 REG32(0xE000E280u)

#define RX_MASK (QEMU_UART_RX_CAPACITY - 1u)
_Static_assert((QEMU_UART_RX_CAPACITY & RX_MASK) == 0u, "QEMU_UART_RX_CAPACITY: a power of two");

static const uint32_t kBase[QEMU_UART_COUNT] = {0x40004000u, 0x40005000u, 0x40006000u};
static const uint32_t kRxIrq[QEMU_UART_COUNT] = {0u, 2u, 4u};

typedef struct {
  volatile uint8_t data[QEMU_UART_RX_CAPACITY];
  volatile uint32_t head; /* written by the handler, free running */
  volatile uint32_t tail; /* written by the main context, free running */
  volatile bool stalled;  /* the ring was full: a byte waits in the UART */
  uint32_t stalls;
  uint32_t tx_timeouts;
} rx_ring;

static rx_ring rings[QEMU_UART_COUNT];

/* Clears the RX interrupt before reading the data register: a byte that
 * arrives after the last read raises it again (cleared after the reads, it
 * would be lost and QEMU would deliver nothing more). */
static void rx_drain(uint32_t u) {
  const uint32_t b = kBase[u];
  rx_ring* r = &rings[u];
  UART_INTSTATUS(b) = INT_RX;
  for (uint32_t n = 0; n < QEMU_UART_RX_CAPACITY && (UART_STATE(b) & STATE_RXFULL) != 0u; ++n) {
    const uint32_t h = r->head;
    if (h - r->tail >= QEMU_UART_RX_CAPACITY) {
      r->stalled = true;
      return;
    }
    r->data[h & RX_MASK] = (uint8_t)(UART_DATA(b) & 0xFFu);
    r->head = h + 1u;
  }
}

void UARTRX0_Handler(void) { rx_drain(0u); }
void UARTRX1_Handler(void) { rx_drain(1u); }
void UARTRX2_Handler(void) { rx_drain(2u); }

void qemu_uart_init(void) {
  for (uint32_t u = 0; u < QEMU_UART_COUNT; ++u) {
    const uint32_t b = kBase[u];
    UART_CTRL(b) = 0u;
    UART_BAUDDIV(b) = QEMU_UART_BAUDDIV;
    UART_INTSTATUS(b) = 0xFu;
    UART_CTRL(b) = CTRL_TX_EN | CTRL_RX_EN | CTRL_RX_INTEN;
    NVIC_ICPR0 = 1u << kRxIrq[u];
    NVIC_ISER0 = 1u << kRxIrq[u];
  }
}

bool qemu_uart_rx_pending(uint32_t u) { return u < QEMU_UART_COUNT && rings[u].head != rings[u].tail; }

bool qemu_uart_rx_pop(uint32_t u, uint8_t* byte) {
  if (u >= QEMU_UART_COUNT) return false;
  rx_ring* r = &rings[u];
  const uint32_t t = r->tail;
  if (r->head == t) return false;
  *byte = r->data[t & RX_MASK];
  r->tail = t + 1u;
  if (r->stalled) {
    /* Room again: take the waiting byte(s) with the handler held off. */
    uint32_t primask;
    __asm__ volatile("mrs %0, primask\n\tcpsid i" : "=r"(primask)::"memory");
    r->stalled = false;
    ++r->stalls;
    rx_drain(u);
    __asm__ volatile("msr primask, %0" ::"r"(primask) : "memory");
  }
  return true;
}

uint32_t qemu_uart_rx_stalls(uint32_t u) { return u < QEMU_UART_COUNT ? rings[u].stalls : 0u; }

static bool wait_tx(uint32_t b) {
  for (uint32_t spin = 0; spin < QEMU_UART_TX_SPIN_LIMIT; ++spin)
    if ((UART_STATE(b) & STATE_TXFULL) == 0u) return true;
  return false;
}

int32_t qemu_uart_write(uint32_t u, const char* bytes, uint32_t n) {
  if (u >= QEMU_UART_COUNT) return -1;
  const uint32_t b = kBase[u];
  for (uint32_t i = 0; i < n; ++i) {
    if (!wait_tx(b)) {
      ++rings[u].tx_timeouts;
      return -1;
    }
    UART_DATA(b) = (uint8_t)bytes[i];
  }
  return 0;
}

bool qemu_uart_tx_idle(uint32_t u) {
  if (u >= QEMU_UART_COUNT) return false;
  if (wait_tx(kBase[u])) return true;
  ++rings[u].tx_timeouts;
  return false;
}

uint32_t qemu_uart_tx_timeouts(uint32_t u) { return u < QEMU_UART_COUNT ? rings[u].tx_timeouts : 0u; }
