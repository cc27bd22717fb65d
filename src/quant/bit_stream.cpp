// Bit stream, least significant bit first: bit i of the stream is bit (i % 8) of
// byte i / 8, and a value's bit 0 comes first.
#include <algorithm>
#include <string>

#include "vela/error.h"
#include "vela/quantize.h"

namespace vela::quant {
namespace {

uint64_t low_mask(int bits) { return bits >= 64 ? ~uint64_t(0) : (uint64_t(1) << bits) - 1; }

void check_width(const char* function, int bits) {
  if (bits < 0 || bits > 64)
    throw Error(std::string("vela::quant::") + function + ": bits = " + std::to_string(bits) +
                " is outside [0, 64]");
}

}  // namespace

void BitWriter::write(uint64_t value, int bits) {
  check_width("BitWriter::write", bits);
  if ((value & ~low_mask(bits)) != 0)
    throw Error("vela::quant::BitWriter::write: value " + std::to_string(value) + " does not fit in " +
                std::to_string(bits) + " bits");
  int done = 0;
  while (done < bits) {
    const int used = int(bit_size_ & 7);
    if (used == 0) bytes_.push_back(0);
    const int take = std::min(8 - used, bits - done);
    bytes_.back() = uint8_t(bytes_.back() | (((value >> done) & low_mask(take)) << used));
    done += take;
    bit_size_ += uint64_t(take);
  }
}

void BitReader::fail_read(uint64_t bit_offset, int bits) const {
  check_width("BitReader::read", bits);
  throw Error("vela::quant::BitReader::read: " + std::to_string(bits) + " bits at bit " +
              std::to_string(bit_offset) + " go past the end of a " + std::to_string(bytes_.size()) +
              "-byte stream");
}

uint64_t BitReader::read_tail(uint64_t first_byte, int shift) const {
  uint64_t value = 0;
  for (uint64_t i = first_byte; i < bytes_.size(); ++i)
    value |= uint64_t(bytes_[i]) << (8 * (i - first_byte));
  return value >> shift;
}

}  // namespace vela::quant
