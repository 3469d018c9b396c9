/* Private to the board: semihosting operation numbers and the raw call. */
#ifndef QEMU_MPS2_SEMIHOST_H
#define QEMU_MPS2_SEMIHOST_H

#include <stdint.h>

#define SEMIHOST_SYS_WRITE0 0x04u
#define SEMIHOST_SYS_EXIT 0x18u
#define ADP_STOPPED_APPLICATION_EXIT 0x20026u
#define ADP_STOPPED_RUN_TIME_ERROR_UNKNOWN 0x20023u

int32_t board_semihost(uint32_t op, const void* arg);
__attribute__((noreturn)) void board_semihost_exit(int status); /* no stdio flush */

#endif /* QEMU_MPS2_SEMIHOST_H */
