// libpng glue. The setjmp frames (write_frame, read_frame) hold no C++ objects: everything
// with a destructor lives in the caller, so a longjmp out of libpng skips nothing.
#include "png_io.hpp"

#include <png.h>

#include <cstring>
#include <memory>

#include "wisp/error.hpp"

namespace wisp::png {
namespace {

struct Context {
  // reading
  const uint8_t* data = nullptr;
  size_t size = 0;
  size_t pos = 0;
  // writing
  std::vector<uint8_t>* out = nullptr;
  char message[256] = {0};
};

void on_error(png_structp p, png_const_charp msg) {
  auto* c = static_cast<Context*>(png_get_error_ptr(p));
  std::strncpy(c->message, msg ? msg : "libpng error", sizeof(c->message) - 1);
  png_longjmp(p, 1);
}
void on_warning(png_structp, png_const_charp) {}

void on_read(png_structp p, png_bytep dst, png_size_t n) {
  auto* c = static_cast<Context*>(png_get_io_ptr(p));
  if (n > c->size - c->pos) png_error(p, "truncated: expected more data");
  std::memcpy(dst, c->data + c->pos, n);
  c->pos += n;
}
void on_write(png_structp p, png_bytep src, png_size_t n) {
  auto* c = static_cast<Context*>(png_get_io_ptr(p));
  c->out->insert(c->out->end(), src, src + n);
}
void on_flush(png_structp) {}

uint16_t swap_invalid(uint16_t v, uint16_t invalid) {
  return v == invalid ? 0 : (v == 0 ? invalid : v);
}

struct WriteJob {
  png_uint_32 width, height;
  int bit_depth, color_type;
  bool bgr, swap16;
  const WriteOptions* options;
  png_bytep* rows;
  png_text* text;  // null when there is none
};

bool write_frame(png_structp p, png_infop info, const WriteJob& j) {
  if (setjmp(png_jmpbuf(p))) return false;
  png_set_IHDR(p, info, j.width, j.height, j.bit_depth, j.color_type, PNG_INTERLACE_NONE,
               PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  png_set_compression_level(p, j.options->level);
  png_set_compression_strategy(p, j.options->strategy);
  if (j.text) png_set_text(p, info, j.text, 1);
  png_write_info(p, info);
  if (j.bgr) png_set_bgr(p);
  if (j.swap16) png_set_swap(p);
  png_write_image(p, j.rows);
  png_write_end(p, nullptr);
  return true;
}

struct ReadResult {
  png_uint_32 width = 0, height = 0;
  int channels = 0, bit_depth = 0;
  bool has_invalid = false;
  long invalid = 0;
};

bool read_header(png_structp p, png_infop info, bool want_bgr, ReadResult& r) {
  if (setjmp(png_jmpbuf(p))) return false;
  png_read_info(p, info);
  int bit_depth, color_type;
  png_get_IHDR(p, info, &r.width, &r.height, &bit_depth, &color_type, nullptr, nullptr, nullptr);
  if (color_type == PNG_COLOR_TYPE_PALETTE) png_set_palette_to_rgb(p);
  if (color_type == PNG_COLOR_TYPE_GRAY && bit_depth < 8) png_set_expand_gray_1_2_4_to_8(p);
  if (color_type & PNG_COLOR_MASK_ALPHA) png_set_strip_alpha(p);
  const bool grey = !(color_type & PNG_COLOR_MASK_COLOR);
  if (!grey && bit_depth == 16) png_set_strip_16(p);
  if (grey && bit_depth == 16) png_set_swap(p);  // PNG is big-endian, pixels are host order
  if (!grey && want_bgr) png_set_bgr(p);
  png_textp text = nullptr;
  int n = 0;
  png_get_text(p, info, &text, &n);
  for (int i = 0; i < n; ++i)
    if (std::strcmp(text[i].key, kInvalidKey) == 0 && text[i].text) {
      r.has_invalid = true;
      r.invalid = std::strtol(text[i].text, nullptr, 10);
    }
  png_read_update_info(p, info);
  r.channels = png_get_channels(p, info);
  r.bit_depth = png_get_bit_depth(p, info);
  return true;
}

bool read_rows(png_structp p, png_bytep* rows) {
  if (setjmp(png_jmpbuf(p))) return false;
  png_read_image(p, rows);
  png_read_end(p, nullptr);
  return true;
}

}  // namespace

void encode(const Image& raw, const WriteOptions& options, std::vector<uint8_t>& out) {
  if (!raw.data || raw.data->size() != raw.raw_size() || raw.width <= 0 || raw.height <= 0)
    throw DataError("png encode: expected " + std::to_string(raw.raw_size()) +
                    " bytes of pixels, found " + std::to_string(raw.data ? raw.data->size() : 0));
  Context ctx;
  out.clear();  // keeps its capacity
  out.reserve(raw.raw_size() / 2);
  ctx.out = &out;
  const int bpp = bytes_per_pixel(raw.format);
  const size_t stride = static_cast<size_t>(raw.width) * bpp;
  const uint8_t* pixels = raw.data->data();
  std::vector<uint8_t> swapped;
  const bool depth = raw.format == PixelFormat::kDepth16;
  if (depth && options.invalid != 0) {
    swapped.resize(raw.data->size());
    const auto* in = reinterpret_cast<const uint16_t*>(pixels);
    auto* o = reinterpret_cast<uint16_t*>(swapped.data());
    for (size_t i = 0, n = raw.data->size() / 2; i < n; ++i) o[i] = swap_invalid(in[i], options.invalid);
    pixels = swapped.data();
  }
  std::vector<png_bytep> rows(raw.height);
  for (int y = 0; y < raw.height; ++y) rows[y] = const_cast<png_bytep>(pixels + y * stride);
  std::string value = std::to_string(options.invalid);
  png_text text{};
  text.compression = PNG_TEXT_COMPRESSION_NONE;
  text.key = const_cast<char*>(kInvalidKey);
  text.text = value.data();
  WriteJob job{static_cast<png_uint_32>(raw.width),
               static_cast<png_uint_32>(raw.height),
               depth ? 16 : 8,
               bpp == 3 ? PNG_COLOR_TYPE_RGB : PNG_COLOR_TYPE_GRAY,
               raw.format == PixelFormat::kBgr8,
               depth,
               &options,
               rows.data(),
               depth && options.invalid != 0 ? &text : nullptr};
  png_structp p = png_create_write_struct(PNG_LIBPNG_VER_STRING, &ctx, on_error, on_warning);
  png_infop info = p ? png_create_info_struct(p) : nullptr;
  if (!info) throw Error("png encode: out of memory", kExitFailure);
  png_set_write_fn(p, &ctx, on_write, on_flush);
  const bool ok = write_frame(p, info, job);
  png_destroy_write_struct(&p, &info);
  if (!ok) throw Error(std::string("png encode: ") + ctx.message, kExitFailure);
}

void decode(const uint8_t* data, size_t size, bool want_bgr, double depth_unit_m, Image& img) {
  static const uint8_t kSignature[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1A, '\n'};
  if (size < 8 || std::memcmp(data, kSignature, 8) != 0)
    throw DataError("png stream: expected the PNG signature, found other bytes at byte offset 0");
  Context ctx;
  ctx.data = data;
  ctx.size = size;
  png_structp p = png_create_read_struct(PNG_LIBPNG_VER_STRING, &ctx, on_error, on_warning);
  png_infop info = p ? png_create_info_struct(p) : nullptr;
  if (!info) throw Error("png decode: out of memory", kExitFailure);
  // A corrupt header must not make us allocate gigabytes.
  png_set_user_limits(p, 1u << 15, 1u << 15);
  png_set_read_fn(p, &ctx, on_read);
  auto fail = [&]() {
    png_destroy_read_struct(&p, &info, nullptr);
    throw DataError(std::string("png stream: ") + ctx.message + " at byte offset " +
                    std::to_string(ctx.pos));
  };
  ReadResult r;
  if (!read_header(p, info, want_bgr, r)) fail();
  PixelFormat format;
  if (r.channels == 1 && r.bit_depth == 16)
    format = PixelFormat::kDepth16;
  else if (r.channels == 1 && r.bit_depth == 8)
    format = PixelFormat::kGray8;
  else if (r.channels == 3 && r.bit_depth == 8)
    format = want_bgr ? PixelFormat::kBgr8 : PixelFormat::kRgb8;
  else {
    std::snprintf(ctx.message, sizeof(ctx.message), "unsupported layout: %d channels of %d bits",
                  r.channels, r.bit_depth);
    ctx.pos = 16;  // IHDR
    fail();
  }
  if (static_cast<uint64_t>(r.width) * r.height > (uint64_t{1} << 26)) {
    std::snprintf(ctx.message, sizeof(ctx.message), "image of %ux%u pixels is too large",
                  static_cast<unsigned>(r.width), static_cast<unsigned>(r.height));
    ctx.pos = 16;
    fail();
  }
  img.width = static_cast<int>(r.width);
  img.height = static_cast<int>(r.height);
  img.format = format;
  img.depth_unit_m = depth_unit_m;
  img.encoding.clear();
  std::vector<uint8_t>& pixels = reusable_bytes(img, img.raw_size());
  const size_t stride = static_cast<size_t>(img.width) * bytes_per_pixel(img.format);
  std::vector<png_bytep> rows(img.height);
  for (int y = 0; y < img.height; ++y) rows[y] = pixels.data() + y * stride;
  if (!read_rows(p, rows.data())) fail();
  png_destroy_read_struct(&p, &info, nullptr);
  if (img.format == PixelFormat::kDepth16 && r.has_invalid && r.invalid > 0 && r.invalid < 65536) {
    auto* px = reinterpret_cast<uint16_t*>(pixels.data());
    const auto inv = static_cast<uint16_t>(r.invalid);
    for (size_t i = 0, n = pixels.size() / 2; i < n; ++i) px[i] = swap_invalid(px[i], inv);
  }
}

}  // namespace wisp::png
