// Bit stream: LSB-first layout, every width 0..64 at every alignment, and reads
// that never leave the buffer (the buffer is an exact heap allocation, so ASan
// would report any overread).
#include <gtest/gtest.h>

#include <cstdint>
#include <cstring>
#include <memory>
#include <random>
#include <vector>

#include "vela/error.h"
#include "vela/quantize.h"

namespace vq = vela::quant;

namespace {

uint64_t mask(int bits) { return bits >= 64 ? ~uint64_t(0) : (uint64_t(1) << bits) - 1; }

// A copy of `bytes` in a heap block of exactly its size.
struct ExactBuffer {
  explicit ExactBuffer(const std::vector<uint8_t>& bytes)
      : data(new uint8_t[bytes.size() ? bytes.size() : 1]), size(bytes.size()) {
    if (size) std::memcpy(data.get(), bytes.data(), size);
  }
  std::span<const uint8_t> span() const { return {data.get(), size}; }
  std::unique_ptr<uint8_t[]> data;
  size_t size;
};

// Calls check(bytes, reader) for random streams of 1..24 bytes, each read from an
// exact heap allocation.
template <class Check>
void for_short_streams(uint64_t seed, Check check) {
  std::mt19937_64 rng(seed);
  for (size_t size = 1; size <= 24; ++size) {
    std::vector<uint8_t> bytes(size);
    for (uint8_t& b : bytes) b = uint8_t(rng());
    const ExactBuffer buffer(bytes);
    check(bytes, vq::BitReader(buffer.span()));
  }
}

}  // namespace

TEST(BitStream, LayoutIsLeastSignificantBitFirst) {
  vq::BitWriter writer;
  writer.write(0b101, 3);
  writer.write(0b11110, 5);
  writer.write(0xABC, 12);
  ASSERT_EQ(writer.bit_size(), 20u);
  ASSERT_EQ(writer.bytes().size(), 3u);
  EXPECT_EQ(writer.bytes()[0], 0b11110101);
  EXPECT_EQ(writer.bytes()[1], 0xBC);
  EXPECT_EQ(writer.bytes()[2], 0x0A);
}

TEST(BitStream, RandomFieldsRoundTrip) {
  std::mt19937_64 rng(7);
  struct Field {
    uint64_t offset, value;
    int bits;
  };
  std::vector<Field> fields;
  vq::BitWriter writer;
  for (int i = 0; i < 5000; ++i) {
    const int bits = int(rng() % 65);
    const uint64_t value = rng() & mask(bits);
    fields.push_back({writer.bit_size(), value, bits});
    writer.write(value, bits);
  }
  const ExactBuffer buffer(writer.bytes());
  const vq::BitReader reader(buffer.span());
  for (const Field& f : fields) ASSERT_EQ(reader.read(f.offset, f.bits), f.value) << "at bit " << f.offset;
}

TEST(BitStream, EveryWidthAtEveryAlignmentNearTheEnd) {
  // 64-bit values straddling the word boundary, and reads inside the last 8 bytes
  // (the bytewise tail), for streams of 1..24 bytes.
  for_short_streams(11, [](const std::vector<uint8_t>& bytes, const vq::BitReader& reader) {
    const uint64_t total = bytes.size() * 8;
    for (uint64_t offset = 0; offset <= total; ++offset) {
      for (int bits = 0; bits <= 64 && offset + uint64_t(bits) <= total; ++bits) {
        uint64_t expected = 0;
        for (int i = 0; i < bits; ++i) {
          const uint64_t at = offset + uint64_t(i);
          expected |= uint64_t((bytes[at / 8] >> (at % 8)) & 1) << i;
        }
        ASSERT_EQ(reader.read(offset, bits), expected) << "size " << bytes.size() << " offset " << offset;
      }
    }
  });
}

TEST(BitStream, UnmaskedReadsHoldTheFieldInTheirLowBits) {
  // Every width at every alignment: the low bits are read()'s, and past the end it
  // throws as read() does, overflowing offsets and bad widths included.
  for_short_streams(13, [](const std::vector<uint8_t>& bytes, const vq::BitReader& reader) {
    const uint64_t total = bytes.size() * 8;
    for (uint64_t offset = 0; offset <= total + 8; ++offset) {
      for (int bits = 0; bits <= 64; ++bits) {
        if (offset + uint64_t(bits) <= total) {
          ASSERT_EQ(reader.read_unmasked(offset, bits) & mask(bits), reader.read(offset, bits))
              << "size " << bytes.size() << " offset " << offset << " bits " << bits;
        } else {
          EXPECT_THROW(reader.read_unmasked(offset, bits), vela::Error)
              << "size " << bytes.size() << " offset " << offset;
        }
      }
    }
    EXPECT_THROW(reader.read_unmasked(~uint64_t(0) - 2, 8), vela::Error);
    EXPECT_THROW(reader.read_unmasked(0, -1), vela::Error);
    EXPECT_THROW(reader.read_unmasked(0, 65), vela::Error);
  });
}

TEST(BitStream, ReadsPastTheEndThrow) {
  const std::vector<uint8_t> bytes(9, 0xFF);
  const ExactBuffer buffer(bytes);
  const vq::BitReader reader(buffer.span());
  EXPECT_EQ(reader.read(72, 0), 0u);
  EXPECT_EQ(reader.read(8, 64), ~uint64_t(0));
  EXPECT_THROW(reader.read(9, 64), vela::Error);
  EXPECT_THROW(reader.read(69, 4), vela::Error);
  EXPECT_THROW(reader.read(73, 0), vela::Error);
  EXPECT_THROW(reader.read(~uint64_t(0) - 2, 8), vela::Error);  // no overflow in the check
  EXPECT_THROW(reader.read(0, 65), vela::Error);
  EXPECT_THROW(reader.read(0, -1), vela::Error);
  const vq::BitReader empty(std::span<const uint8_t>{});
  EXPECT_EQ(empty.read(0, 0), 0u);
  EXPECT_THROW(empty.read(0, 1), vela::Error);
}

TEST(BitStream, WriterRejectsValuesThatDoNotFit) {
  vq::BitWriter writer;
  EXPECT_THROW(writer.write(8, 3), vela::Error);
  EXPECT_THROW(writer.write(1, 0), vela::Error);
  EXPECT_THROW(writer.write(0, 65), vela::Error);
  EXPECT_EQ(writer.bit_size(), 0u);
  writer.write(~uint64_t(0), 64);
  writer.write(0, 0);
  EXPECT_EQ(writer.bit_size(), 64u);
  EXPECT_EQ(writer.bytes().size(), 8u);
}
