// Bounds-checked little-endian input over one region of a file: every read that
// would pass the region's end throws vela::Error("FILE: byte OFFSET: …").
#pragma once

#include <cstdint>
#include <span>
#include <string>

namespace vela::io {

class ByteReader {
 public:
  // Reads bytes [begin, end) of `file`; offsets in messages are file offsets.
  // `region` names the part being read ("header", "track headers", …).
  ByteReader(std::span<const uint8_t> file, uint64_t begin, uint64_t end, const std::string& source,
             const std::string& region);

  uint8_t u8(const char* what);
  uint32_t u32(const char* what);
  uint64_t u64(const char* what);
  float f32(const char* what);
  double f64(const char* what);
  // LEB128; rejects encodings longer than needed and values above `max`.
  uint64_t varint(const char* what, uint64_t max);
  int64_t zigzag(const char* what);
  std::span<const uint8_t> bytes(uint64_t count, const char* what);

  uint64_t position() const { return position_; }
  uint64_t remaining() const { return end_ - position_; }
  // Throws unless the region has been read to its end.
  void expect_end() const;

  [[noreturn]] void fail(const std::string& what) const { fail_at(position_, what); }
  [[noreturn]] void fail_at(uint64_t offset, const std::string& what) const;

 private:
  const uint8_t* take(uint64_t count, const char* what);

  std::span<const uint8_t> file_;
  uint64_t position_;
  uint64_t end_;
  const std::string& source_;
  std::string region_;
};

}  // namespace vela::io
