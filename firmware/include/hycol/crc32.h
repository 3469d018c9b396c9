/* CRC-32 (IEEE 802.3, reflected polynomial 0xEDB88320): the zlib crc32.
 *
 * Incremental: start with crc = 0, feed bytes, the value after the last call
 * is the CRC (hycol_crc32_update(0, "123456789", 9) == 0xCBF43926). A
 * 16-entry nibble table keeps it at 64 bytes of flash. */
#ifndef HYCOL_CRC32_H
#define HYCOL_CRC32_H

#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

uint32_t hycol_crc32_update(uint32_t crc, const uint8_t* data, uint32_t length);

#ifdef __cplusplus
}
#endif

#endif /* HYCOL_CRC32_H */
