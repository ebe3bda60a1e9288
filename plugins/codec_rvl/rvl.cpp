// RVL coding. Speed comes from three things: a lookup table for the common short codes (|delta|
// < 256 on the way in, one or two nibbles on the way out), a 64-bit nibble accumulator that
// flushes words without a branch, and the invalid<->0 swap folded into the one pass over the
// pixels. Safety comes from the decoder's reader: it never loads past the last whole word
// (missing words read as zero nibbles) and every run is checked against the pixels left, so a
// corrupt stream can only produce an error, found at the latest at the end of its run.
#include "rvl.hpp"

#include <algorithm>
#include <array>
#include <cstring>
#include <string>

#include "wisp/error.hpp"

namespace wisp::rvl {
namespace {

static_assert(__BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__, "RVL words are little-endian");
inline void store_le32(uint8_t* p, uint32_t v) { std::memcpy(p, &v, 4); }
inline uint32_t load_le32(const uint8_t* p) {
  uint32_t v;
  std::memcpy(&v, p, 4);
  return v;
}
inline uint64_t load64(const uint16_t* p) {
  uint64_t v;
  std::memcpy(&v, p, 8);
  return v;
}
constexpr uint64_t kLanes = 0x0001000100010001ull;

/// First index in [i, n) whose pixel is not `c` (4 pixels a step while all match).
inline size_t skip_equal(const uint16_t* px, size_t i, size_t n, uint16_t c) {
  const uint64_t cccc = c * kLanes;
  while (i + 4 <= n && load64(px + i) == cccc) i += 4;
  while (i < n && px[i] == c) ++i;
  return i;
}
/// First index in [i, n) whose pixel is `c` (4 pixels a step while none matches).
inline size_t skip_unequal(const uint16_t* px, size_t i, size_t n, uint16_t c) {
  const uint64_t cccc = c * kLanes;
  while (i + 4 <= n) {
    const uint64_t y = load64(px + i) ^ cccc;  // a zero lane is a pixel equal to c
    if ((y - kLanes) & ~y & (kLanes << 15)) break;
    i += 4;
  }
  while (i < n && px[i] != c) ++i;
  return i;
}

/// invalid <-> 0, everything else unchanged; a bijection that undoes itself.
inline uint16_t swap_invalid(uint16_t v, uint16_t invalid) {
  const uint16_t hit = static_cast<uint16_t>(0u - static_cast<unsigned>((v == invalid) | (v == 0)));
  return static_cast<uint16_t>(v ^ (hit & invalid));
}

/// The nibbles of `u`, first (least significant group) in the most significant position.
struct Vle {
  uint64_t code;
  unsigned nibbles;
};
constexpr Vle vle(uint64_t u) {
  Vle r{0, 0};
  do {
    uint64_t nib = u & 7;
    u >>= 3;
    if (u) nib |= 8;
    r.code = (r.code << 4) | nib;
    ++r.nibbles;
  } while (u);
  return r;
}

// Encoder table: code | nibbles << 12 for every u < 512 (at most three nibbles).
constexpr unsigned kShortCodes = 512;
constexpr std::array<uint16_t, kShortCodes> make_encode_table() {
  std::array<uint16_t, kShortCodes> t{};
  for (unsigned u = 0; u < kShortCodes; ++u) {
    const Vle v = vle(u);
    t[u] = static_cast<uint16_t>(v.code | v.nibbles << 12);
  }
  return t;
}
constexpr auto kEncodeTable = make_encode_table();

// Decoder table over the next two nibbles: value | length << 8, length 0 when the chain is
// longer than two nibbles.
constexpr std::array<uint16_t, 256> make_decode_table() {
  std::array<uint16_t, 256> t{};
  for (unsigned b = 0; b < 256; ++b) {
    const unsigned first = b >> 4, second = b & 15;
    if (!(first & 8))
      t[b] = static_cast<uint16_t>(first | 1u << 8);
    else if (!(second & 8))
      t[b] = static_cast<uint16_t>(((first & 7) | (second & 7) << 3) | 2u << 8);
    else
      t[b] = 0;
  }
  return t;
}
constexpr auto kDecodeTable = make_decode_table();

// Decoder group table, indexed by the continuation bits of the next 8 nibbles (bit 7 - i for
// nibble i): how many values made of one- or two-nibble chains start the window, where each
// starts, whether it has two nibbles, and how many nibbles they use.
struct Group {
  uint8_t count;
  uint8_t nibbles;
  uint8_t shift[8];     // right shift of the window that brings the value's first nibble down
  uint8_t two_mask[8];  // 0x38 when the value's second nibble counts, else 0
};
constexpr std::array<Group, 256> make_group_table() {
  std::array<Group, 256> t{};
  for (unsigned idx = 0; idx < 256; ++idx) {
    Group g{};
    unsigned i = 0;
    while (i < 8) {
      const bool more = (idx >> (7 - i)) & 1;
      if (!more) {
        g.shift[g.count] = static_cast<uint8_t>(28 - 4 * i);
        g.two_mask[g.count++] = 0;
        i += 1;
      } else if (i + 1 < 8 && !((idx >> (6 - i)) & 1)) {
        g.shift[g.count] = static_cast<uint8_t>(28 - 4 * i);
        g.two_mask[g.count++] = 0x38;
        i += 2;
      } else {
        break;
      }
    }
    g.nibbles = static_cast<uint8_t>(i);
    for (unsigned q = g.count; q < 8; ++q) g.shift[q] = 28;  // unused slots: any valid shift
    t[idx] = g;
  }
  return t;
}
constexpr auto kGroups = make_group_table();

// Zigzag decoding of the six-bit values a group yields, as 16-bit increments.
constexpr std::array<uint16_t, 64> make_unzig_table() {
  std::array<uint16_t, 64> t{};
  for (unsigned u = 0; u < 64; ++u) t[u] = static_cast<uint16_t>((u >> 1) ^ (0u - (u & 1)));
  return t;
}
constexpr auto kUnzig = make_unzig_table();

/// The continuation bits of the 8 nibbles of `w` as an 8-bit index (nibble 0 -> bit 7).
inline unsigned continuation_bits(uint32_t w) {
  uint32_t x = (w >> 3) & 0x11111111u;
  x = (x | x >> 3) & 0x03030303u;
  x = (x | x >> 6) & 0x000F000Fu;
  return (x | x >> 12) & 0xFFu;
}

/// Packs nibbles into little-endian 32-bit words, most significant nibble first. Needs 4 bytes
/// of slack after the write position: it stores every time and advances only on a full word.
struct NibbleWriter {
  uint8_t* p;
  uint64_t acc = 0;
  unsigned pending = 0;  // nibbles in acc not yet written, < 8 between calls

  /// Appends `n` <= 8 nibbles held in `code`, first nibble most significant.
  inline void put(uint64_t code, unsigned n) {
    acc = (acc << (4 * n)) | code;
    pending += n;
    const unsigned full = pending >= 8;
    pending -= 8 * full;
    store_le32(p, static_cast<uint32_t>(acc >> (4 * pending)));
    p += 4 * full;
  }
  void put(const Vle& v) {
    if (v.nibbles > 8) put(v.code >> 32, v.nibbles - 8);
    put(v.code & 0xFFFFFFFFu, v.nibbles > 8 ? 8 : v.nibbles);
  }
  void finish() {
    if (!pending) return;
    store_le32(p, static_cast<uint32_t>(acc << (32 - 4 * pending)));
    p += 4;
  }
};

inline uint32_t zigzag(uint16_t v, uint16_t prev) {
  const int32_t d = static_cast<int32_t>(v) - static_cast<int32_t>(prev);
  return (static_cast<uint32_t>(d) << 1) ^ static_cast<uint32_t>(d >> 31);
}
inline void put_delta(NibbleWriter& w, uint32_t u) {
  if (u < kShortCodes) {
    const uint16_t t = kEncodeTable[u];
    w.put(t & 0xFFFu, t >> 12);
  } else {
    const Vle c = vle(u);
    w.put(c.code, c.nibbles);
  }
}

template <bool kSwap>
void encode_impl(const uint16_t* px, size_t count, uint16_t invalid, std::vector<uint8_t>& out) {
  const size_t start = out.size();
  // Real depth needs well under a byte a pixel; incompressible frames grow the buffer.
  out.resize(start + count + 64);
  NibbleWriter w{out.data() + start};
  auto reserve = [&](size_t bytes) {
    const size_t at = static_cast<size_t>(w.p - out.data());
    if (out.size() - at >= bytes + 8) return;
    out.resize(std::max(out.size() * 2, at + bytes + 8));
    w.p = out.data() + at;
  };
  constexpr size_t kBlock = 4096;  // pixels between capacity checks
  uint16_t prev = 0;
  size_t i = 0;
  while (i < count) {
    // A coded zero is a raw `invalid`; the run scans need no swap.
    const size_t z = skip_equal(px, i, count, invalid);
    const size_t k = skip_unequal(px, z, count, invalid);
    reserve(16);
    w.put(vle(z - i));
    w.put(vle(k - z));
    for (size_t b = z; b < k; b += kBlock) {
      const size_t e = std::min(k, b + kBlock);
      reserve(3 * (e - b));
      size_t j = b;
      // Four pixels a step: nearly always all four deltas take one or two nibbles; their
      // codes are joined into one group (at most 8 nibbles) and written with one put().
      for (; j + 4 <= e; j += 4) {
        uint32_t u[4];
        for (int q = 0; q < 4; ++q) {
          const uint16_t v = kSwap ? swap_invalid(px[j + q], invalid) : px[j + q];
          u[q] = zigzag(v, prev);
          prev = v;
        }
        if ((u[0] | u[1] | u[2] | u[3]) < 64) {
          uint32_t group = 0;
          unsigned nibbles = 0;
          for (int q = 0; q < 4; ++q) {
            const uint16_t t = kEncodeTable[u[q]];
            const unsigned n = t >> 12;
            group = group << (4 * n) | (t & 0xFFu);
            nibbles += n;
          }
          w.put(group, nibbles);
        } else {
          for (int q = 0; q < 4; ++q) put_delta(w, u[q]);
        }
      }
      for (; j < e; ++j) {
        const uint16_t v = kSwap ? swap_invalid(px[j], invalid) : px[j];
        put_delta(w, zigzag(v, prev));
        prev = v;
      }
    }
    i = k;
  }
  w.finish();
  out.resize(static_cast<size_t>(w.p - out.data()));
}

/// Reads nibbles from whole little-endian words; past the last whole word it reads zero
/// nibbles and `overrun()` tells. Never loads out of bounds.
class NibbleReader {
 public:
  NibbleReader(const uint8_t* in, size_t size) : in_(in), words_end_(size & ~size_t{3}) {}

  /// Tops the buffer up to at least 32 bits, without a branch on the data.
  inline void refill() {
    const uint32_t need = avail_ <= 32;
    const uint32_t word = pos_ + 4 <= words_end_ ? load_le32(in_ + pos_) : 0;
    bits_ |= static_cast<uint64_t>(word & (0u - need)) << ((32 - avail_) & 63);
    avail_ += 32 * need;
    pos_ += 4 * need;
  }
  /// The next 32 bits (8 nibbles), first nibble most significant. Call after refill().
  uint32_t peek32() const { return static_cast<uint32_t>(bits_ >> 32); }
  uint32_t peek8() const { return static_cast<uint32_t>(bits_ >> 56); }
  void skip(unsigned nibbles) {
    bits_ <<= 4 * nibbles;
    avail_ -= 4 * nibbles;
  }
  /// Nibbles consumed so far.
  size_t position() const { return pos_ * 2 - avail_ / 4; }
  bool overrun() const { return position() > words_end_ * 2; }
  size_t words_end() const { return words_end_; }

 private:
  const uint8_t* in_;
  size_t words_end_;
  size_t pos_ = 0;     // next byte to load
  uint64_t bits_ = 0;  // unread nibbles, left-aligned
  unsigned avail_ = 0; // unread bits in bits_
};

class Decoder {
 public:
  Decoder(const uint8_t* in, size_t size, size_t base) : r_(in, size), size_(size), base_(base) {}

  /// Byte offset (in the whole message) of nibble `n` of the stream.
  size_t offset_of(size_t n) const { return base_ + 4 * (n / 8) + 3 - (n % 8) / 2; }

  [[noreturn]] void fail(size_t nibble, const std::string& what) const {
    throw DataError("rvl stream: " + what + " at byte offset " + std::to_string(offset_of(nibble)));
  }
  void check_overrun(size_t pixels_left) const {
    if (r_.overrun())
      throw DataError("rvl stream: truncated: expected more data with " +
                      std::to_string(pixels_left) + " pixels left, stream ends at byte offset " +
                      std::to_string(base_ + size_));
  }

  /// A run length: up to 11 nibbles (32 bits).
  uint64_t run() {
    const size_t at = r_.position();
    uint64_t value = 0;
    for (unsigned shift = 0;; shift += 3) {
      if (shift > 30) fail(at, "run length longer than 11 nibbles");
      r_.refill();
      const uint32_t nib = r_.peek32() >> 28;
      r_.skip(1);
      value |= static_cast<uint64_t>(nib & 7) << shift;
      if (!(nib & 8)) return value;
    }
  }

  /// A zigzag delta longer than two nibbles (at most six: |delta| <= 65535).
  uint32_t long_delta() {
    const size_t at = r_.position();
    const uint32_t w = r_.peek32();
    const uint32_t ends = ~w & 0x88888888u;  // bit 3 of each nibble that ends a chain
    if (!ends) fail(at, "nibble chain longer than 8 nibbles");
    const unsigned n = static_cast<unsigned>(__builtin_clz(ends)) / 4 + 1;
    uint32_t u = 0;
    for (unsigned i = 0; i < n; ++i) u |= ((w >> (28 - 4 * i)) & 7u) << (3 * i);
    if (u > 2u * 65535u)
      fail(at, "pixel delta " + std::to_string(u) + " (zigzag) out of the 16-bit range");
    r_.skip(n);
    return u;
  }

  /// One value (after refill()): updates `prev`, returns the output pixel.
  template <bool kSwap>
  inline uint16_t one_value(uint16_t& prev, uint16_t invalid) {
    const uint16_t t = kDecodeTable[r_.peek8()];
    uint32_t u;
    if (t) {
      u = t & 0xFFu;
      r_.skip(t >> 8);
    } else {
      u = long_delta();
    }
    prev = static_cast<uint16_t>(prev + ((u >> 1) ^ (0u - (u & 1))));
    return kSwap ? swap_invalid(prev, invalid) : prev;
  }

  template <bool kSwap>
  size_t run_all(uint16_t* out, size_t count, uint16_t invalid) {
    uint16_t prev = 0;
    size_t left = count;
    while (left) {
      const size_t at = r_.position();
      const uint64_t zeros = run();
      const uint64_t values = run();
      check_overrun(left);
      if (zeros + values == 0) fail(at, "run pair of zero length (no pixel advances)");
      if (zeros > left)
        fail(at, "run of " + std::to_string(zeros) + " zeros but only " + std::to_string(left) +
                     " pixels left");
      std::fill_n(out, zeros, invalid);  // a coded zero decodes to `invalid`
      out += zeros;
      left -= zeros;
      if (values > left)
        fail(at, "run of " + std::to_string(values) + " values but only " +
                     std::to_string(left) + " pixels left");
      uint16_t* const end = out + values;
      // Nearly every delta on real depth takes one or two nibbles. Each step decodes all such
      // values at the start of the next 8 nibbles at once: a table over their continuation
      // bits says where each value starts; all eight slots are computed and `count` kept, so
      // there is no branch per pixel. A longer chain first in the window goes the slow way.
      while (end - out >= 8) {
        r_.refill();
        const uint32_t w = r_.peek32();
        const Group& g = kGroups[continuation_bits(w)];
        if (g.count == 0) {
          *out++ = one_value<kSwap>(prev, invalid);
          continue;
        }
        const uint64_t w8 = static_cast<uint64_t>(w) << 8;  // second nibbles, shifted right
        uint16_t after[9];
        after[0] = prev;
        for (unsigned q = 0; q < 8; ++q) {
          const unsigned shift = g.shift[q];
          const uint32_t u = ((w >> shift) & 7u) |
                             (static_cast<uint32_t>(w8 >> (shift + 1)) & g.two_mask[q]);
          after[q + 1] = static_cast<uint16_t>(after[q] + kUnzig[u]);
          out[q] = kSwap ? swap_invalid(after[q + 1], invalid) : after[q + 1];
        }
        prev = after[g.count];
        out += g.count;
        r_.skip(g.nibbles);
      }
      while (out != end) {
        r_.refill();
        *out++ = one_value<kSwap>(prev, invalid);
      }
      left -= values;
      check_overrun(left);
    }
    const size_t used = (r_.position() + 7) / 8 * 4;
    if (used != size_)
      throw DataError("rvl stream: " + std::to_string(size_ - used) +
                      " bytes after the end of the stream at byte offset " +
                      std::to_string(base_ + used));
    return used;
  }

 private:
  NibbleReader r_;
  size_t size_;
  size_t base_;
};

}  // namespace

void encode(const uint16_t* pixels, size_t count, uint16_t invalid, std::vector<uint8_t>& out) {
  if (invalid == 0)
    encode_impl<false>(pixels, count, invalid, out);
  else
    encode_impl<true>(pixels, count, invalid, out);
}

size_t decode(const uint8_t* in, size_t size, size_t base_offset, uint16_t* pixels, size_t count,
              uint16_t invalid) {
  Decoder d(in, size, base_offset);
  return invalid == 0 ? d.run_all<false>(pixels, count, invalid)
                      : d.run_all<true>(pixels, count, invalid);
}

}  // namespace wisp::rvl
