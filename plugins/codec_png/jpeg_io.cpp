// libjpeg glue. As with libpng, errors longjmp: the setjmp frames hold no C++ objects.
#include "jpeg_io.hpp"

#include <algorithm>
#include <csetjmp>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <string>

#include <jpeglib.h>

#include "wisp/error.hpp"

namespace wisp::jpeg {
namespace {

struct ErrorManager {
  jpeg_error_mgr base;  // first: libjpeg hands us a pointer to it
  std::jmp_buf jump;
  char message[JMSG_LENGTH_MAX];
};

void on_error(j_common_ptr c) {
  auto* e = reinterpret_cast<ErrorManager*>(c->err);
  (*c->err->format_message)(c, e->message);
  std::longjmp(e->jump, 1);
}
void on_message(j_common_ptr) {}

J_COLOR_SPACE space_of(PixelFormat f) {
  switch (f) {
    case PixelFormat::kGray8: return JCS_GRAYSCALE;
    case PixelFormat::kBgr8: return JCS_EXT_BGR;
    default: return JCS_RGB;
  }
}

// A destination writing straight into the caller's vector (jpeg_mem_dest would malloc a
// buffer of its own each frame); it grows by doubling and keeps its capacity across frames.
struct VectorDest {
  jpeg_destination_mgr base;  // first: libjpeg hands us a pointer to it
  std::vector<uint8_t>* out;
};
void dest_init(j_compress_ptr c) {
  auto* d = reinterpret_cast<VectorDest*>(c->dest);
  d->out->resize(std::max<size_t>(d->out->capacity(), 64 * 1024));
  d->base.next_output_byte = d->out->data();
  d->base.free_in_buffer = d->out->size();
}
boolean dest_grow(j_compress_ptr c) {  // the buffer is full
  auto* d = reinterpret_cast<VectorDest*>(c->dest);
  const size_t used = d->out->size();
  d->out->resize(2 * used);
  d->base.next_output_byte = d->out->data() + used;
  d->base.free_in_buffer = d->out->size() - used;
  return TRUE;
}
void dest_term(j_compress_ptr c) {
  auto* d = reinterpret_cast<VectorDest*>(c->dest);
  d->out->resize(d->out->size() - d->base.free_in_buffer);
}

bool compress(jpeg_compress_struct& c, ErrorManager& err, const Image& raw, int quality,
              VectorDest& dest) {
  if (setjmp(err.jump)) return false;
  jpeg_create_compress(&c);
  dest.base.init_destination = dest_init;
  dest.base.empty_output_buffer = dest_grow;
  dest.base.term_destination = dest_term;
  c.dest = &dest.base;
  c.image_width = static_cast<JDIMENSION>(raw.width);
  c.image_height = static_cast<JDIMENSION>(raw.height);
  c.input_components = bytes_per_pixel(raw.format);
  c.in_color_space = space_of(raw.format);
  jpeg_set_defaults(&c);
  jpeg_set_quality(&c, quality, TRUE);
  jpeg_start_compress(&c, TRUE);
  const size_t stride = static_cast<size_t>(raw.width) * c.input_components;
  while (c.next_scanline < c.image_height) {
    JSAMPROW row = const_cast<JSAMPROW>(raw.data->data() + c.next_scanline * stride);
    jpeg_write_scanlines(&c, &row, 1);
  }
  jpeg_finish_compress(&c);
  return true;
}

bool read_header(jpeg_decompress_struct& d, ErrorManager& err, const uint8_t* data, size_t size,
                 bool want_bgr) {
  if (setjmp(err.jump)) return false;
  jpeg_mem_src(&d, data, static_cast<unsigned long>(size));
  jpeg_read_header(&d, TRUE);
  if (d.num_components == 1)
    d.out_color_space = JCS_GRAYSCALE;
  else
    d.out_color_space = want_bgr ? JCS_EXT_BGR : JCS_RGB;
  jpeg_start_decompress(&d);
  return true;
}

bool read_rows(jpeg_decompress_struct& d, ErrorManager& err, uint8_t* out, size_t stride) {
  if (setjmp(err.jump)) return false;
  while (d.output_scanline < d.output_height) {
    JSAMPROW row = out + d.output_scanline * stride;
    jpeg_read_scanlines(&d, &row, 1);
  }
  jpeg_finish_decompress(&d);
  return true;
}

}  // namespace

void encode(const Image& raw, int quality, std::vector<uint8_t>& out) {
  if (!raw.data || raw.data->size() != raw.raw_size() || raw.width <= 0 || raw.height <= 0)
    throw DataError("jpeg encode: expected " + std::to_string(raw.raw_size()) +
                    " bytes of pixels, found " + std::to_string(raw.data ? raw.data->size() : 0));
  jpeg_compress_struct c{};
  ErrorManager err{};
  c.err = jpeg_std_error(&err.base);
  err.base.error_exit = on_error;
  err.base.output_message = on_message;
  VectorDest dest{};
  dest.out = &out;
  const bool ok = compress(c, err, raw, quality, dest);
  jpeg_destroy_compress(&c);
  if (!ok) throw Error(std::string("jpeg encode: ") + err.message, kExitFailure);
}

void decode(const uint8_t* data, size_t size, bool want_bgr, Image& img) {
  jpeg_decompress_struct d{};
  ErrorManager err{};
  d.err = jpeg_std_error(&err.base);
  err.base.error_exit = on_error;
  err.base.output_message = on_message;
  jpeg_create_decompress(&d);
  auto fail = [&]() {
    const size_t at = d.src ? size - d.src->bytes_in_buffer : 0;
    jpeg_destroy_decompress(&d);
    throw DataError(std::string("jpeg stream: ") + err.message + " at byte offset " +
                    std::to_string(at));
  };
  if (size == 0) {
    std::strcpy(err.message, "empty stream");
    fail();
  }
  if (!read_header(d, err, data, size, want_bgr)) fail();
  if (static_cast<uint64_t>(d.output_width) * d.output_height > (uint64_t{1} << 26)) {
    std::snprintf(err.message, sizeof(err.message), "image of %ux%u pixels is too large",
                  d.output_width, d.output_height);
    fail();
  }
  img.width = static_cast<int>(d.output_width);
  img.height = static_cast<int>(d.output_height);
  img.format = d.output_components == 1 ? PixelFormat::kGray8
               : want_bgr               ? PixelFormat::kBgr8
                                        : PixelFormat::kRgb8;
  img.encoding.clear();
  std::vector<uint8_t>& pixels = reusable_bytes(img, img.raw_size());
  if (!read_rows(d, err, pixels.data(), static_cast<size_t>(img.width) * d.output_components))
    fail();
  jpeg_destroy_decompress(&d);
}

}  // namespace wisp::jpeg
