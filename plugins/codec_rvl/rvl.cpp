// RVL coding, two kernels with the same output.
//
// Scalar (portable): the encoder joins four deltas a step into one code group from a lookup
// table and writes them through a 64-bit nibble accumulator that flushes words without a
// branch; the decoder reads nibbles from a 64-bit buffer and decodes every one- and two-nibble
// value at the start of the next eight nibbles at once from a table over their continuation
// bits.
//
// SSE4.1 (x86-64, chosen at run time): the decoder first spreads the stream to one nibble a
// byte in stream order (pshufb), then each step loads 16 nibbles, finds from their continuation
// bits (pmovmskb) how many whole one- and two-nibble values they hold, assembles those values in
// byte lanes, left-packs them with a table shuffle, undoes the zigzag and adds them up with an
// 8-lane prefix sum: up to 16 pixels a step with no branch per pixel; longer chains, run
// lengths and the last pixels go through a branch-free 64-bit varint gather. The encoder
// computes 8 deltas at once, checks they are all small (|d| < 32), builds their one- or
// two-nibble codes in byte lanes, left-packs them by a table on the 8 "two nibbles" bits into a
// small nibble-per-byte buffer that stays in L1, and packs that into words (pmaddubsw, pshufb);
// run scans compare 8 pixels at once.
//
// Safety: both decoders check every run against the pixels left and every chain against its
// longest legal length and value; the scalar reader never loads past the last whole word
// (missing words read as zero nibbles), the SSE decoder's nibble copy has zero padding past the
// end that every load stays within, and it stops as soon as it has used more nibbles than the
// stream holds. The errors (message and byte offset) are the same for both kernels.
#include "rvl.hpp"

#include <algorithm>
#include <array>
#include <cstring>
#include <memory>
#include <string>

#include "wisp/error.hpp"

#if defined(__x86_64__) || defined(__i386__)
#define WISP_RVL_X86 1
#include <immintrin.h>
#endif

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

// --- errors, the same for both decoders ----------------------------------------------------

/// Byte offset (in the whole message) of nibble `n` of a stream that starts at `base`.
inline size_t offset_of(size_t base, size_t n) { return base + 4 * (n / 8) + 3 - (n % 8) / 2; }

[[noreturn]] void fail_at(size_t base, size_t nibble, const std::string& what) {
  throw DataError("rvl stream: " + what + " at byte offset " + std::to_string(offset_of(base, nibble)));
}
[[noreturn]] void fail_truncated(size_t base, size_t size, size_t pixels_left) {
  throw DataError("rvl stream: truncated: expected more data with " + std::to_string(pixels_left) +
                  " pixels left, stream ends at byte offset " + std::to_string(base + size));
}
[[noreturn]] void fail_long_run(size_t base, size_t at) {
  fail_at(base, at, "run length longer than 11 nibbles");
}
[[noreturn]] void fail_long_chain(size_t base, size_t at) {
  fail_at(base, at, "nibble chain longer than 8 nibbles");
}
[[noreturn]] void fail_delta(size_t base, size_t at, uint32_t u) {
  fail_at(base, at, "pixel delta " + std::to_string(u) + " (zigzag) out of the 16-bit range");
}
constexpr uint32_t kMaxZigzag = 2u * 65535u;  // |delta| <= 65535

/// The checks on a run pair read at nibble `at`, in the order both decoders make them.
inline void check_runs(size_t base, size_t at, uint64_t zeros, uint64_t values, size_t left) {
  if (zeros + values == 0) fail_at(base, at, "run pair of zero length (no pixel advances)");
  if (zeros > left)
    fail_at(base, at, "run of " + std::to_string(zeros) + " zeros but only " +
                          std::to_string(left) + " pixels left");
  if (values > left - zeros)
    fail_at(base, at, "run of " + std::to_string(values) + " values but only " +
                          std::to_string(left - zeros) + " pixels left");
}
/// Bytes the stream used once `nibbles` are read; anything after them is an error.
inline size_t check_end(size_t base, size_t size, size_t nibbles) {
  const size_t used = (nibbles + 7) / 8 * 4;
  if (used != size)
    throw DataError("rvl stream: " + std::to_string(size - used) +
                    " bytes after the end of the stream at byte offset " +
                    std::to_string(base + used));
  return used;
}

class Decoder {
 public:
  Decoder(const uint8_t* in, size_t size, size_t base) : r_(in, size), size_(size), base_(base) {}

  [[noreturn]] void fail(size_t nibble, const std::string& what) const {
    fail_at(base_, nibble, what);
  }
  void check_overrun(size_t pixels_left) const {
    if (r_.overrun()) fail_truncated(base_, size_, pixels_left);
  }

  /// A run length: up to 11 nibbles (32 bits).
  uint64_t run() {
    const size_t at = r_.position();
    uint64_t value = 0;
    for (unsigned shift = 0;; shift += 3) {
      if (shift > 30) fail_long_run(base_, at);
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
    if (!ends) fail_long_chain(base_, at);
    const unsigned n = static_cast<unsigned>(__builtin_clz(ends)) / 4 + 1;
    uint32_t u = 0;
    for (unsigned i = 0; i < n; ++i) u |= ((w >> (28 - 4 * i)) & 7u) << (3 * i);
    if (u > kMaxZigzag) fail_delta(base_, at, u);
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
      check_runs(base_, at, zeros, values, left);
      std::fill_n(out, zeros, invalid);  // a coded zero decodes to `invalid`
      out += zeros;
      left -= zeros;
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
    return check_end(base_, size_, r_.position());
  }

 private:
  NibbleReader r_;
  size_t size_;
  size_t base_;
};


/// Pixels equal to `invalid` minus pixels equal to 0 (scalar).
long long excess_invalid_scalar(const uint16_t* px, size_t count, uint16_t invalid) {
  long long d = 0;
  for (size_t i = 0; i < count; ++i) d += (px[i] == invalid) - (px[i] == 0);
  return d;
}

// --- SSE4.1 kernels ------------------------------------------------------------------------
#if WISP_RVL_X86
#define WISP_RVL_SSE __attribute__((target("sse4.1,popcnt")))

bool sse41_supported() {
  static const bool ok = [] {
    __builtin_cpu_init();
    return __builtin_cpu_supports("sse4.1") && __builtin_cpu_supports("popcnt");
  }();
  return ok;
}

struct alignas(16) Shuffle {
  uint8_t b[16];
};

// Decoder: for an 8-bit mask of the lanes holding a value's last nibble, the lanes in order
// (then 0x80, which pshufb turns into 0).
constexpr std::array<Shuffle, 256> make_pack_table() {
  std::array<Shuffle, 256> t{};
  for (unsigned m = 0; m < 256; ++m) {
    unsigned k = 0;
    for (unsigned i = 0; i < 8; ++i)
      if (m >> i & 1) t[m].b[k++] = static_cast<uint8_t>(i);
    while (k < 16) t[m].b[k++] = 0x80;
  }
  return t;
}
alignas(16) constexpr auto kPack = make_pack_table();

// Encoder: 8 pixels' codes sit in byte pairs (first nibble, second nibble); bit k of the mask
// says pixel k's code has two nibbles. The shuffle keeps every first nibble and the second
// ones the mask names, in order.
constexpr std::array<Shuffle, 256> make_code_table() {
  std::array<Shuffle, 256> t{};
  for (unsigned m = 0; m < 256; ++m) {
    unsigned k = 0;
    for (unsigned i = 0; i < 8; ++i) {
      t[m].b[k++] = static_cast<uint8_t>(2 * i);
      if (m >> i & 1) t[m].b[k++] = static_cast<uint8_t>(2 * i + 1);
    }
    while (k < 16) t[m].b[k++] = 0x80;
  }
  return t;
}
alignas(16) constexpr auto kCodes = make_code_table();

inline uint64_t load64(const uint8_t* p) {
  uint64_t v;
  std::memcpy(&v, p, 8);
  return v;
}
constexpr uint64_t kBit3 = 0x0808080808080808ull;  // continuation bits of 8 nibble bytes
constexpr uint64_t kLow3 = 0x0707070707070707ull;

/// The value of the first `n` (1-8) nibble bytes of `x` (first nibble least significant).
inline uint64_t gather3(uint64_t x, unsigned n) {
  uint64_t v = x & kLow3 & (~0ull >> (64 - 8 * n));
  v = (v | v >> 5) & 0x003F003F003F003Full;
  v = (v | v >> 10) & 0x00000FFF00000FFFull;
  return (v | v >> 20) & 0xFFFFFFull;
}

/// Stream words -> one nibble a byte, stream order. `nib` has room for 8 * words.
WISP_RVL_SSE void spread_nibbles(const uint8_t* in, size_t words, uint8_t* nib) {
  const __m128i rev = _mm_setr_epi8(3, 2, 1, 0, 7, 6, 5, 4, 11, 10, 9, 8, 15, 14, 13, 12);
  const __m128i low4 = _mm_set1_epi8(0x0F);
  size_t w = 0;
  for (; w + 4 <= words; w += 4) {
    const __m128i x =
        _mm_shuffle_epi8(_mm_loadu_si128(reinterpret_cast<const __m128i*>(in + 4 * w)), rev);
    const __m128i hi = _mm_and_si128(_mm_srli_epi16(x, 4), low4);
    const __m128i lo = _mm_and_si128(x, low4);
    _mm_storeu_si128(reinterpret_cast<__m128i*>(nib + 8 * w), _mm_unpacklo_epi8(hi, lo));
    _mm_storeu_si128(reinterpret_cast<__m128i*>(nib + 8 * w + 16), _mm_unpackhi_epi8(hi, lo));
  }
  for (; w < words; ++w) {
    const uint32_t v = load_le32(in + 4 * w);
    for (unsigned i = 0; i < 8; ++i) nib[8 * w + i] = static_cast<uint8_t>(v >> (28 - 4 * i) & 15);
  }
}

/// The SSE decoder over the nibble copy `nib_` (`total_` nibbles, then at least kPad zeros).
class SseDecoder {
 public:
  static constexpr size_t kPad = 64;

  SseDecoder(const uint8_t* nib, size_t total, size_t size, size_t base)
      : nib_(nib), total_(total), size_(size), base_(base) {}

  /// A run length at pos_ (pos_ <= total_): up to 11 nibbles.
  uint64_t run() {
    const uint64_t x = load64(nib_ + pos_);
    const uint64_t ends = ~x & kBit3;
    if (ends) {
      const unsigned n = static_cast<unsigned>(__builtin_ctzll(ends)) / 8 + 1;
      pos_ += n;
      return gather3(x, n);
    }
    const uint64_t y = load64(nib_ + pos_ + 8);
    const uint64_t ends2 = ~y & kBit3 & 0xFFFFFFull;  // nibbles 9-11
    if (!ends2) fail_long_run(base_, pos_);
    const unsigned n = static_cast<unsigned>(__builtin_ctzll(ends2)) / 8 + 1;
    pos_ += 8 + n;
    return gather3(x, 8) | gather3(y, n) << 24;
  }

  /// One zigzag delta at pos_ (pos_ <= total_), any length.
  uint32_t delta() {
    const uint64_t x = load64(nib_ + pos_);
    const uint64_t ends = ~x & kBit3;
    if (!ends) fail_long_chain(base_, pos_);
    const unsigned n = static_cast<unsigned>(__builtin_ctzll(ends)) / 8 + 1;
    const uint32_t u = static_cast<uint32_t>(gather3(x, n));
    if (u > kMaxZigzag) fail_delta(base_, pos_, u);
    pos_ += n;
    return u;
  }

  template <bool kSwap>
  WISP_RVL_SSE size_t run_all(uint16_t* out, size_t count, uint16_t invalid) {
    uint16_t* const out_end = out + count;
    uint16_t prev = 0;
    size_t left = count;
    while (left) {
      const size_t at = pos_;
      const uint64_t zeros = run();
      const uint64_t values = run();
      if (pos_ > total_) fail_truncated(base_, size_, left);
      check_runs(base_, at, zeros, values, left);
      fill(out, zeros, invalid);
      out += zeros;
      left -= zeros + values;
      uint16_t* const end = out + values;
      out = values_sse<kSwap>(out, end, out_end, prev, invalid, left);
      while (out != end) {
        if (pos_ > total_) fail_truncated(base_, size_, left);
        prev = static_cast<uint16_t>(prev + unzig(delta()));
        *out++ = kSwap ? swap_invalid(prev, invalid) : prev;
      }
      if (pos_ > total_) fail_truncated(base_, size_, left);
    }
    return check_end(base_, size_, pos_);
  }

 private:
  static uint16_t unzig(uint32_t u) { return static_cast<uint16_t>((u >> 1) ^ (0u - (u & 1))); }

  /// `n` pixels of `v`: 8 a store while they last (the output is big enough: `n` <= pixels left).
  WISP_RVL_SSE static void fill(uint16_t* out, uint64_t n, uint16_t v) {
    const __m128i vv = _mm_set1_epi16(static_cast<short>(v));
    uint16_t* const end = out + n;
    for (; end - out >= 8; out += 8) _mm_storeu_si128(reinterpret_cast<__m128i*>(out), vv);
    while (out != end) *out++ = v;
  }

  /// Decodes values into [out, end) 16 nibbles a step while a whole step's stores fit before
  /// `out_end` and the stream lasts; returns where it stopped (the caller does the rest).
  /// One function by design: its SSE registers stay live across the loop's steps.
  template <bool kSwap>
  WISP_RVL_SSE uint16_t* values_sse(uint16_t* out, uint16_t* const end, uint16_t* const out_end,
                                    uint16_t& prev_io, uint16_t invalid, size_t left_after) {
    const __m128i seven = _mm_set1_epi8(7);
    const __m128i one = _mm_set1_epi8(1);
    const __m128i low7 = _mm_set1_epi8(0x7F);
    const __m128i eight = _mm_set1_epi8(8);
    const __m128i last = _mm_set1_epi16(0x0F0E);  // broadcast of lane 7
    const __m128i inv = _mm_set1_epi16(static_cast<short>(invalid));
    const __m128i zero = _mm_setzero_si128();
    __m128i prev = _mm_set1_epi16(static_cast<short>(prev_io));
    size_t pos = pos_;
    while (out != end && out_end - out >= 16) {
      if (pos > total_) fail_truncated(base_, size_, left_after);
      const __m128i v = _mm_loadu_si128(reinterpret_cast<const __m128i*>(nib_ + pos));
      const unsigned cont = static_cast<unsigned>(_mm_movemask_epi8(_mm_slli_epi16(v, 4)));
      // Whole one- and two-nibble chains from the start: stop before a chain that runs past
      // the window or is three nibbles or longer (two continuation bits in a row).
      const unsigned straddle = 16 - (cont >> 15);
      const unsigned longer = static_cast<unsigned>(__builtin_ctz((cont & (cont >> 1)) | 0x10000u));
      const unsigned take = longer < straddle ? longer : straddle;
      unsigned ends = ~cont & ((1u << take) - 1);
      unsigned nibbles = take;
      const size_t room = static_cast<size_t>(end - out);
      if (room < 16 && static_cast<size_t>(_mm_popcnt_u32(ends)) > room) {
        while (static_cast<size_t>(_mm_popcnt_u32(ends)) > room)
          ends &= ~(0x80000000u >> __builtin_clz(ends));
        nibbles = 32 - static_cast<unsigned>(__builtin_clz(ends));
      }
      if (!ends) {  // a chain of three nibbles or more first
        pos_ = pos;
        uint16_t p = static_cast<uint16_t>(_mm_extract_epi16(prev, 0));
        p = static_cast<uint16_t>(p + unzig(delta()));
        pos = pos_;
        *out++ = kSwap ? swap_invalid(p, invalid) : p;
        prev = _mm_set1_epi16(static_cast<short>(p));
        continue;
      }
      // Byte lane i: the value whose last nibble is lane i (when it is one).
      const __m128i low = _mm_and_si128(v, seven);
      const __m128i before = _mm_slli_si128(v, 1);
      const __m128i joined = _mm_or_si128(_mm_and_si128(before, seven), _mm_slli_epi16(low, 3));
      const __m128i value = _mm_blendv_epi8(low, joined, _mm_cmpgt_epi8(before, seven));
      // Zigzag back to signed bytes (values < 64): (u >> 1) ^ -(u & 1).
      const __m128i delta8 = _mm_xor_si128(_mm_and_si128(_mm_srli_epi16(value, 1), low7),
                                           _mm_sub_epi8(zero, _mm_and_si128(value, one)));
      const unsigned lo = ends & 0xFF, hi = ends >> 8;
      const __m128i a = _mm_shuffle_epi8(
          delta8, _mm_load_si128(reinterpret_cast<const __m128i*>(kPack[lo].b)));
      const __m128i b = _mm_shuffle_epi8(
          delta8,
          _mm_or_si128(_mm_load_si128(reinterpret_cast<const __m128i*>(kPack[hi].b)), eight));
      __m128i da = _mm_cvtepi8_epi16(a), db = _mm_cvtepi8_epi16(b);
      da = _mm_add_epi16(da, _mm_slli_si128(da, 2));
      db = _mm_add_epi16(db, _mm_slli_si128(db, 2));
      da = _mm_add_epi16(da, _mm_slli_si128(da, 4));
      db = _mm_add_epi16(db, _mm_slli_si128(db, 4));
      da = _mm_add_epi16(da, _mm_slli_si128(da, 8));
      db = _mm_add_epi16(db, _mm_slli_si128(db, 8));
      // Lanes past the last value add 0, so lane 7 always holds the last pixel.
      const __m128i ra = _mm_add_epi16(da, prev);
      const __m128i rb = _mm_add_epi16(db, _mm_shuffle_epi8(ra, last));
      prev = _mm_shuffle_epi8(rb, last);
      const unsigned na = static_cast<unsigned>(_mm_popcnt_u32(lo));
      const unsigned nb = static_cast<unsigned>(_mm_popcnt_u32(hi));
      if (kSwap) {
        const __m128i ha = _mm_or_si128(_mm_cmpeq_epi16(ra, inv), _mm_cmpeq_epi16(ra, zero));
        const __m128i hb = _mm_or_si128(_mm_cmpeq_epi16(rb, inv), _mm_cmpeq_epi16(rb, zero));
        _mm_storeu_si128(reinterpret_cast<__m128i*>(out),
                         _mm_xor_si128(ra, _mm_and_si128(ha, inv)));
        _mm_storeu_si128(reinterpret_cast<__m128i*>(out + na),
                         _mm_xor_si128(rb, _mm_and_si128(hb, inv)));
      } else {
        _mm_storeu_si128(reinterpret_cast<__m128i*>(out), ra);
        _mm_storeu_si128(reinterpret_cast<__m128i*>(out + na), rb);
      }
      out += na + nb;
      pos += nibbles;
    }
    pos_ = pos;
    prev_io = static_cast<uint16_t>(_mm_extract_epi16(prev, 0));
    return out;
  }

  const uint8_t* nib_;
  size_t total_;
  size_t size_;
  size_t base_;
  size_t pos_ = 0;  // nibbles read
};

template <bool kSwap>
WISP_RVL_SSE size_t decode_sse(const uint8_t* in, size_t size, size_t base, uint16_t* px,
                               size_t count, uint16_t invalid) {
  const size_t words = size / 4;
  // Kept per thread and grown only: a fresh 8-bytes-a-word buffer each frame (0.35 MB for a
  // 7-Scenes frame) is above malloc's mmap threshold, and faulting it in cost more than the
  // decode. Per thread keeps decode() reentrant.
  thread_local std::vector<uint8_t> scratch;
  const size_t need = 8 * words + SseDecoder::kPad;
  if (scratch.size() < need) scratch.resize(need);
  uint8_t* nib = scratch.data();
  spread_nibbles(in, words, nib);
  std::memset(nib + 8 * words, 0, SseDecoder::kPad);
  SseDecoder d(nib, 8 * words, size, base);
  return d.run_all<kSwap>(px, count, invalid);
}

/// First index in [i, n) whose pixel is not `c`.
WISP_RVL_SSE size_t skip_equal_sse(const uint16_t* px, size_t i, size_t n, uint16_t c) {
  const __m128i cc = _mm_set1_epi16(static_cast<short>(c));
  for (; i + 8 <= n; i += 8) {
    const __m128i x = _mm_loadu_si128(reinterpret_cast<const __m128i*>(px + i));
    const unsigned m = static_cast<unsigned>(_mm_movemask_epi8(_mm_cmpeq_epi16(x, cc))) ^ 0xFFFFu;
    if (m) return i + static_cast<unsigned>(__builtin_ctz(m)) / 2;
  }
  while (i < n && px[i] == c) ++i;
  return i;
}
/// First index in [i, n) whose pixel is `c`.
WISP_RVL_SSE size_t skip_unequal_sse(const uint16_t* px, size_t i, size_t n, uint16_t c) {
  const __m128i cc = _mm_set1_epi16(static_cast<short>(c));
  for (; i + 16 <= n; i += 16) {
    const __m128i x = _mm_loadu_si128(reinterpret_cast<const __m128i*>(px + i));
    const __m128i y = _mm_loadu_si128(reinterpret_cast<const __m128i*>(px + i + 8));
    const unsigned m = static_cast<unsigned>(_mm_movemask_epi8(
        _mm_packs_epi16(_mm_cmpeq_epi16(x, cc), _mm_cmpeq_epi16(y, cc))));
    if (m) return i + static_cast<unsigned>(__builtin_ctz(m));
  }
  while (i < n && px[i] != c) ++i;
  return i;
}

/// Nibble bytes -> stream words: 32 nibbles (16 bytes) a step; `n` a multiple of 32.
WISP_RVL_SSE void pack_nibbles(const uint8_t* nib, size_t n, uint8_t* dst) {
  const __m128i pair = _mm_set1_epi16(0x0110);  // first nibble * 16 + second
  const __m128i rev = _mm_setr_epi8(3, 2, 1, 0, 7, 6, 5, 4, 11, 10, 9, 8, 15, 14, 13, 12);
  for (size_t i = 0; i < n; i += 32) {
    const __m128i x = _mm_loadu_si128(reinterpret_cast<const __m128i*>(nib + i));
    const __m128i y = _mm_loadu_si128(reinterpret_cast<const __m128i*>(nib + i + 16));
    const __m128i bytes = _mm_packus_epi16(_mm_maddubs_epi16(x, pair), _mm_maddubs_epi16(y, pair));
    _mm_storeu_si128(reinterpret_cast<__m128i*>(dst + i / 2), _mm_shuffle_epi8(bytes, rev));
  }
}

// Encoder: the nibble bytes (stream order, up to three) of every u < 512 in bytes 0-2, their
// count in byte 3.
constexpr std::array<uint32_t, kShortCodes> make_nibble_bytes_table() {
  std::array<uint32_t, kShortCodes> t{};
  for (unsigned u = 0; u < kShortCodes; ++u) {
    unsigned x = u, n = 0;
    uint32_t bytes = 0;
    do {
      uint32_t nib = x & 7;
      x >>= 3;
      if (x) nib |= 8;
      bytes |= nib << (8 * n++);
    } while (x);
    t[u] = bytes | n << 24;
  }
  return t;
}
constexpr auto kNibbleBytes = make_nibble_bytes_table();

/// The SSE encoder's nibble buffer: one nibble a byte, packed into `out` every kFlush nibbles,
/// so it stays in L1.
class NibbleBuffer {
 public:
  static constexpr size_t kFlush = 4096;
  explicit NibbleBuffer(std::vector<uint8_t>& out) : out_(out) {}

  uint8_t* at() { return buf_ + n_; }
  void advance(size_t k) { n_ += k; }
  /// One delta: short ones from the table with one 4-byte store, longer ones nibble by nibble.
  void put_delta(uint32_t u) {
    if (u < kShortCodes) {
      const uint32_t t = kNibbleBytes[u];
      std::memcpy(buf_ + n_, &t, 4);  // byte 3 is overwritten by what follows
      n_ += t >> 24;
    } else {
      put(u);
    }
  }
  void put(uint64_t u) {  // one varint, any length
    do {
      uint8_t nib = u & 7;
      u >>= 3;
      if (u) nib |= 8;
      buf_[n_++] = nib;
    } while (u);
  }
  /// Call at least every 64 nibbles.
  WISP_RVL_SSE void maybe_flush() {
    if (n_ < kFlush) return;
    const size_t whole = n_ & ~size_t{31};
    const size_t at = out_.size();
    out_.resize(at + whole / 2);
    pack_nibbles(buf_, whole, out_.data() + at);
    std::memcpy(buf_, buf_ + whole, 32);
    n_ -= whole;
  }
  /// Pads the last word with zero nibbles and writes what is left.
  WISP_RVL_SSE void finish() {
    std::memset(buf_ + n_, 0, 32);
    const size_t padded = (n_ + 7) & ~size_t{7};
    const size_t whole = n_ & ~size_t{31};
    const size_t at = out_.size();
    out_.resize(at + padded / 2);
    pack_nibbles(buf_, whole, out_.data() + at);
    if (padded > whole) {
      uint8_t tail[16];
      pack_nibbles(buf_ + whole, 32, tail);
      std::memcpy(out_.data() + at + whole / 2, tail, (padded - whole) / 2);
    }
    n_ = 0;
  }

 private:
  std::vector<uint8_t>& out_;
  size_t n_ = 0;
  alignas(16) uint8_t buf_[kFlush + 256];
};

template <bool kSwap>
WISP_RVL_SSE void encode_sse(const uint16_t* px, size_t count, uint16_t invalid,
                             std::vector<uint8_t>& out) {
  out.reserve(out.size() + count + 64);  // real depth needs well under a byte a pixel
  NibbleBuffer nb(out);
  const __m128i inv = _mm_set1_epi16(static_cast<short>(invalid));
  const __m128i zero = _mm_setzero_si128();
  const __m128i seven = _mm_set1_epi16(7);
  const __m128i eight = _mm_set1_epi16(8);
  const __m128i small = _mm_set1_epi16(31);
  uint16_t prev = 0;
  size_t i = 0;
  while (i < count) {
    // A coded zero is a raw `invalid`; the run scans need no swap.
    const size_t z = skip_equal_sse(px, i, count, invalid);
    const size_t k = skip_unequal_sse(px, z, count, invalid);
    nb.maybe_flush();
    nb.put(z - i);
    nb.put(k - z);
    size_t j = z;
    for (; j + 8 <= k; j += 8) {
      nb.maybe_flush();
      __m128i v = _mm_loadu_si128(reinterpret_cast<const __m128i*>(px + j));
      if (kSwap) {
        const __m128i hit = _mm_or_si128(_mm_cmpeq_epi16(v, inv), _mm_cmpeq_epi16(v, zero));
        v = _mm_xor_si128(v, _mm_and_si128(hit, inv));
      }
      const __m128i p = _mm_insert_epi16(_mm_slli_si128(v, 2), prev, 0);
      const __m128i dist = _mm_or_si128(_mm_subs_epu16(v, p), _mm_subs_epu16(p, v));
      if (!_mm_testz_si128(_mm_subs_epu16(dist, small), _mm_subs_epu16(dist, small))) {
        for (unsigned q = 0; q < 8; ++q) {  // some |delta| >= 32: one at a time
          const uint16_t x = kSwap ? swap_invalid(px[j + q], invalid) : px[j + q];
          nb.put_delta(zigzag(x, prev));
          prev = x;
        }
        continue;
      }
      const __m128i d = _mm_sub_epi16(v, p);
      const __m128i u = _mm_xor_si128(_mm_slli_epi16(d, 1), _mm_srai_epi16(d, 15));  // < 64
      const __m128i two = _mm_cmpgt_epi16(u, seven);
      const __m128i first = _mm_or_si128(_mm_and_si128(u, seven), _mm_and_si128(two, eight));
      const __m128i code = _mm_or_si128(first, _mm_slli_epi16(_mm_srli_epi16(u, 3), 8));
      const unsigned m =
          static_cast<unsigned>(_mm_movemask_epi8(_mm_packs_epi16(two, zero))) & 0xFFu;
      _mm_storeu_si128(
          reinterpret_cast<__m128i*>(nb.at()),
          _mm_shuffle_epi8(code, _mm_load_si128(reinterpret_cast<const __m128i*>(kCodes[m].b))));
      nb.advance(8 + static_cast<unsigned>(_mm_popcnt_u32(m)));
      prev = static_cast<uint16_t>(_mm_extract_epi16(v, 7));
    }
    for (; j < k; ++j) {
      const uint16_t x = kSwap ? swap_invalid(px[j], invalid) : px[j];
      nb.put_delta(zigzag(x, prev));
      prev = x;
    }
    i = k;
  }
  nb.finish();
}

WISP_RVL_SSE long long excess_invalid_sse(const uint16_t* px, size_t count, uint16_t invalid) {
  const __m128i inv = _mm_set1_epi16(static_cast<short>(invalid));
  const __m128i zero = _mm_setzero_si128();
  long long d = 0;
  size_t i = 0;
  while (i + 8 <= count) {
    // 16-bit lane counters, summed before they can overflow.
    __m128i acc = zero;
    const size_t stop = std::min(count & ~size_t{7}, i + 8 * 16384);
    for (; i < stop; i += 8) {
      const __m128i x = _mm_loadu_si128(reinterpret_cast<const __m128i*>(px + i));
      acc = _mm_sub_epi16(acc, _mm_cmpeq_epi16(x, inv));  // +1 per invalid
      acc = _mm_add_epi16(acc, _mm_cmpeq_epi16(x, zero));  // -1 per zero
    }
    alignas(16) int16_t lanes[8];
    _mm_store_si128(reinterpret_cast<__m128i*>(lanes), acc);
    for (int16_t l : lanes) d += l;
  }
  return d + excess_invalid_scalar(px + i, count - i, invalid);
}
#endif  // WISP_RVL_X86

}  // namespace

Kernel resolve(Kernel k) {
#if WISP_RVL_X86
  if (k != Kernel::kScalar && sse41_supported()) return Kernel::kSse41;
#endif
  (void)k;
  return Kernel::kScalar;
}

const char* kernel_name(Kernel k) {
  switch (k) {
    case Kernel::kAuto: return "auto";
    case Kernel::kScalar: return "scalar";
    case Kernel::kSse41: return "sse4.1";
  }
  return "?";
}

uint16_t choose_swap(const uint16_t* pixels, size_t count, uint16_t invalid, Kernel k) {
  if (invalid == 0) return 0;
#if WISP_RVL_X86
  if (resolve(k) == Kernel::kSse41)
    return excess_invalid_sse(pixels, count, invalid) > 0 ? invalid : 0;
#endif
  (void)k;
  return excess_invalid_scalar(pixels, count, invalid) > 0 ? invalid : 0;
}

void encode(const uint16_t* pixels, size_t count, uint16_t swap, std::vector<uint8_t>& out,
            Kernel k) {
#if WISP_RVL_X86
  if (resolve(k) == Kernel::kSse41) {
    if (swap == 0)
      encode_sse<false>(pixels, count, swap, out);
    else
      encode_sse<true>(pixels, count, swap, out);
    return;
  }
#endif
  (void)k;
  if (swap == 0)
    encode_impl<false>(pixels, count, swap, out);
  else
    encode_impl<true>(pixels, count, swap, out);
}

size_t decode(const uint8_t* in, size_t size, size_t base_offset, uint16_t* pixels, size_t count,
              uint16_t swap, Kernel k) {
#if WISP_RVL_X86
  if (resolve(k) == Kernel::kSse41)
    return swap == 0 ? decode_sse<false>(in, size, base_offset, pixels, count, swap)
                     : decode_sse<true>(in, size, base_offset, pixels, count, swap);
#endif
  (void)k;
  Decoder d(in, size, base_offset);
  return swap == 0 ? d.run_all<false>(pixels, count, swap) : d.run_all<true>(pixels, count, swap);
}

}  // namespace wisp::rvl
