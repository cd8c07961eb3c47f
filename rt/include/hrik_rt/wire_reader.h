#pragma once
// A bounds-checked reader of LCM's wire format (big-endian integers and
// IEEE doubles, strings as an int32 length that counts a terminating NUL,
// then the bytes and the NUL). Every read checks the bytes left before it
// touches memory, and a length from the packet is never trusted: negative,
// zero (no room for the NUL), or longer than what remains all fail. Once a
// read fails the reader stays failed, so a decoder may read a whole message
// and test ok() once. No allocation, no exceptions.
#include <cstdint>
#include <cstring>
#include <string_view>

namespace hrik::rt {

class WireReader {
 public:
  WireReader(const void* data, std::int64_t size)
      : p_(static_cast<const unsigned char*>(data)), left_(data == nullptr || size < 0 ? -1 : size) {}

  bool ok() const { return left_ >= 0; }
  // At least `bytes` left to read (a count from the packet checked before a
  // loop over it; false for a negative one, and once a read failed).
  bool holds(std::int64_t bytes) const { return bytes >= 0 && left_ >= bytes; }
  // All bytes consumed and no read failed: a whole message, nothing trailing.
  bool done() const { return left_ == 0; }

  std::uint64_t u64() { return be(8); }
  std::int64_t i64() { return static_cast<std::int64_t>(be(8)); }
  std::int32_t i32() { return static_cast<std::int32_t>(static_cast<std::uint32_t>(be(4))); }
  std::int16_t i16() { return static_cast<std::int16_t>(static_cast<std::uint16_t>(be(2))); }
  std::int8_t i8() { return static_cast<std::int8_t>(static_cast<std::uint8_t>(be(1))); }
  // LCM writes a boolean as one byte; anything but 0 or 1 is not one.
  bool boolean() {
    const std::uint64_t b = be(1);
    if (b > 1) fail();
    return b == 1;
  }
  double f64() {
    const std::uint64_t bits = be(8);
    double d;
    std::memcpy(&d, &bits, sizeof d);
    return d;
  }
  // A string's bytes, without its NUL (a view into the packet; empty on
  // failure). The NUL must be where the length says, and no NUL before it.
  std::string_view string() {
    const std::int32_t n = i32();
    if (!ok() || n < 1 || n > left_) return fail(), std::string_view();
    const char* s = reinterpret_cast<const char*>(p_);
    if (s[n - 1] != '\0' || std::memchr(s, '\0', static_cast<std::size_t>(n - 1)) != nullptr)
      return fail(), std::string_view();
    p_ += n;
    left_ -= n;
    return std::string_view(s, static_cast<std::size_t>(n - 1));
  }

 private:
  void fail() { left_ = -1; }
  std::uint64_t be(int n) {
    if (left_ < n) return fail(), 0;
    std::uint64_t v = 0;
    for (int i = 0; i < n; ++i) v = (v << 8) | p_[i];
    p_ += n;
    left_ -= n;
    return v;
  }

  const unsigned char* p_;
  std::int64_t left_;  // -1 once a read failed
};

}  // namespace hrik::rt
