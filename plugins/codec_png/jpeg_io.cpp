// libjpeg glue. As with libpng, errors longjmp: the setjmp frames hold no C++ objects.
#include "jpeg_io.hpp"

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

bool compress(jpeg_compress_struct& c, ErrorManager& err, const Image& raw, int quality,
              unsigned char** buffer, unsigned long* size) {
  if (setjmp(err.jump)) return false;
  jpeg_create_compress(&c);
  jpeg_mem_dest(&c, buffer, size);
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

std::vector<uint8_t> encode(const Image& raw, int quality) {
  if (!raw.data || raw.data->size() != raw.raw_size() || raw.width <= 0 || raw.height <= 0)
    throw DataError("jpeg encode: expected " + std::to_string(raw.raw_size()) +
                    " bytes of pixels, found " + std::to_string(raw.data ? raw.data->size() : 0));
  jpeg_compress_struct c{};
  ErrorManager err{};
  c.err = jpeg_std_error(&err.base);
  err.base.error_exit = on_error;
  err.base.output_message = on_message;
  unsigned char* buffer = nullptr;
  unsigned long size = 0;
  const bool ok = compress(c, err, raw, quality, &buffer, &size);
  jpeg_destroy_compress(&c);
  std::vector<uint8_t> out;
  if (ok) out.assign(buffer, buffer + size);
  std::free(buffer);
  if (!ok) throw Error(std::string("jpeg encode: ") + err.message, kExitFailure);
  return out;
}

Image decode(const uint8_t* data, size_t size, bool want_bgr) {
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
  Image img;
  img.width = static_cast<int>(d.output_width);
  img.height = static_cast<int>(d.output_height);
  img.format = d.output_components == 1 ? PixelFormat::kGray8
               : want_bgr               ? PixelFormat::kBgr8
                                        : PixelFormat::kRgb8;
  auto pixels = std::make_shared<std::vector<uint8_t>>(img.raw_size());
  if (!read_rows(d, err, pixels->data(), static_cast<size_t>(img.width) * d.output_components))
    fail();
  jpeg_destroy_decompress(&d);
  img.data = std::move(pixels);
  return img;
}

}  // namespace wisp::jpeg
