#include "io/byte_reader.h"

#include <bit>
#include <cstring>

#include "vela/error.h"

namespace vela::io {

ByteReader::ByteReader(std::span<const uint8_t> file, uint64_t begin, uint64_t end, const std::string& source,
                       const std::string& region)
    : file_(file), position_(begin), end_(end), source_(source), region_(region) {
  if (begin > end || end > file.size()) fail_at(begin, "region outside the file");
}

void ByteReader::fail_at(uint64_t offset, const std::string& what) const {
  throw Error(source_ + ": byte " + std::to_string(offset) + ": " + region_ + ": " + what);
}

const uint8_t* ByteReader::take(uint64_t count, const char* what) {
  if (count > remaining())
    fail(std::string("ends before ") + what + " (" + std::to_string(count) + " bytes needed, " +
         std::to_string(remaining()) + " left)");
  const uint8_t* p = file_.data() + position_;
  position_ += count;
  return p;
}

uint8_t ByteReader::u8(const char* what) { return *take(1, what); }

uint32_t ByteReader::u32(const char* what) {
  const uint8_t* p = take(4, what);
  return uint32_t(p[0]) | uint32_t(p[1]) << 8 | uint32_t(p[2]) << 16 | uint32_t(p[3]) << 24;
}

uint64_t ByteReader::u64(const char* what) {
  const uint8_t* p = take(8, what);
  uint64_t v = 0;
  for (int i = 7; i >= 0; --i) v = v << 8 | p[i];
  return v;
}

float ByteReader::f32(const char* what) { return std::bit_cast<float>(u32(what)); }
double ByteReader::f64(const char* what) { return std::bit_cast<double>(u64(what)); }

uint64_t ByteReader::varint(const char* what, uint64_t max) {
  const uint64_t start = position_;
  uint64_t value = 0;
  for (int shift = 0;; shift += 7) {
    const uint8_t byte = u8(what);
    const uint64_t bits = byte & 0x7Fu;
    if (shift == 63 && bits > 1)
      fail_at(start, std::string(what) + ": variable-length integer overflows 64 bits");
    value |= bits << shift;
    if (!(byte & 0x80u)) {
      if (byte == 0 && shift > 0)
        fail_at(start, std::string(what) + ": variable-length integer is not minimal");
      break;
    }
    if (shift == 63) fail_at(start, std::string(what) + ": variable-length integer is longer than 10 bytes");
  }
  if (value > max)
    fail_at(start, std::string(what) + " = " + std::to_string(value) + " exceeds " + std::to_string(max));
  return value;
}

int64_t ByteReader::zigzag(const char* what) {
  const uint64_t v = varint(what, ~uint64_t(0));
  return int64_t(v >> 1) ^ -int64_t(v & 1);
}

std::span<const uint8_t> ByteReader::bytes(uint64_t count, const char* what) {
  const uint8_t* p = take(count, what);
  return {p, size_t(count)};
}

void ByteReader::expect_end() const {
  if (remaining() != 0) fail(std::to_string(remaining()) + " unexpected bytes at the end");
}

}  // namespace vela::io
