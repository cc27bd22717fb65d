// CRC-32 (IEEE 802.3, reflected polynomial 0xEDB88320), the checksum of .vela files.
#pragma once

#include <cstdint>
#include <span>

namespace vela::io {

// CRC of `bytes`, continuing from `crc` (0 to start): crc32(b, crc32(a)) == crc32(a + b).
uint32_t crc32(std::span<const uint8_t> bytes, uint32_t crc = 0);

}  // namespace vela::io
