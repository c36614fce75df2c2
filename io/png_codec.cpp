#include "io/png_codec.hpp"

#include <csetjmp>
#include <cstring>
#include <stdexcept>

#include <png.h>
#include <zlib.h>

#include <opencv2/imgcodecs.hpp>  // the IMREAD_* flags only; nothing of imgcodecs is linked

namespace beamgrasp::io {

namespace {

void add_complaint(png_structp png, png_const_charp message) {
  auto* complaints = static_cast<std::string*>(png_get_error_ptr(png));
  if (complaints->size() > 4096) return;
  if (!complaints->empty()) *complaints += "; ";
  *complaints += message ? message : "(no message)";
}

// libpng's error callback must not return: back to the setjmp of the call in progress.
[[noreturn]] void on_error(png_structp png, png_const_charp message) {
  add_complaint(png, message);
  png_longjmp(png, 1);
}

void on_warning(png_structp png, png_const_charp message) { add_complaint(png, message); }

struct MemoryReader {
  const unsigned char* data;
  size_t size;
  size_t at;
};

void read_from_memory(png_structp png, png_bytep out, size_t n) {
  auto* r = static_cast<MemoryReader*>(png_get_io_ptr(png));
  // The words libpng's own file reader uses, which read_image_file recognises as data cut short.
  if (n > r->size - r->at) png_error(png, "Read Error: the PNG data ends early");
  std::memcpy(out, r->data + r->at, n);
  r->at += n;
}

void write_to_memory(png_structp png, png_bytep in, size_t n) {
  auto* out = static_cast<std::vector<unsigned char>*>(png_get_io_ptr(png));
  out->insert(out->end(), in, in + n);
}

void flush_nothing(png_structp) {}

enum class Outcome { Decoded, Refused, Turned };

// Everything between setjmp and the last libpng call lives here: no C++ object is constructed
// in this frame after the setjmp, so a longjmp out of libpng skips no destructor. `img` and `rows`
// belong to the caller.
Outcome decode_into(png_structp png, png_infop info, MemoryReader& reader, int flags, cv::Mat& img,
                    std::vector<png_bytep>& rows) {
  if (setjmp(png_jmpbuf(png))) return Outcome::Refused;
  png_set_read_fn(png, &reader, read_from_memory);
  png_read_info(png, info);
  // cv::imread turns an image by its EXIF orientation: leave those to imgcodecs itself.
  if (png_get_valid(png, info, PNG_INFO_eXIf)) return Outcome::Turned;

  png_uint_32 width = 0, height = 0;
  int bit_depth = 0, colour_type = 0;
  png_get_IHDR(png, info, &width, &height, &bit_depth, &colour_type, nullptr, nullptr, nullptr);
  if (height > rows.size()) png_error(png, "the image is taller than its header said");

  // The type cv::imread gives (PngDecoder::readHeader, then imread's flags).
  int channels = 1;
  if (colour_type == PNG_COLOR_TYPE_RGB || colour_type == PNG_COLOR_TYPE_PALETTE) {
    png_bytep trans = nullptr;
    int transparent = 0;
    png_color_16p trans_values = nullptr;
    png_get_tRNS(png, info, &trans, &transparent, &trans_values);
    channels = transparent > 0 ? 4 : 3;
  } else if (colour_type == PNG_COLOR_TYPE_GRAY_ALPHA || colour_type == PNG_COLOR_TYPE_RGB_ALPHA) {
    channels = 4;
  }
  int depth = bit_depth == 16 ? CV_16U : CV_8U;
  if (flags == cv::IMREAD_GRAYSCALE) channels = 1, depth = CV_8U;
  if (flags == cv::IMREAD_COLOR) channels = 3, depth = CV_8U;
  img.create(int(height), int(width), CV_MAKETYPE(depth, channels));

  // The transforms PngDecoder::readData asks of libpng, in its order.
  if (depth == CV_8U && bit_depth == 16) png_set_strip_16(png);
  else png_set_swap(png);  // 16-bit samples are big-endian in the file; this host is little-endian
  if (channels < 4) png_set_strip_alpha(png);
  else png_set_tRNS_to_alpha(png);
  if (colour_type == PNG_COLOR_TYPE_PALETTE) png_set_palette_to_rgb(png);
  if ((colour_type & PNG_COLOR_MASK_COLOR) == 0 && bit_depth < 8) png_set_expand_gray_1_2_4_to_8(png);
  if ((colour_type & PNG_COLOR_MASK_COLOR) && channels > 1) png_set_bgr(png);
  else if (channels > 1) png_set_gray_to_rgb(png);
  else png_set_rgb_to_gray(png, 1, 0.299, 0.587);
  png_set_interlace_handling(png);
  png_read_update_info(png, info);

  for (int y = 0; y < img.rows; ++y) rows[size_t(y)] = img.ptr(y);
  png_read_image(png, rows.data());
  png_read_end(png, info);
  return png_get_valid(png, info, PNG_INFO_eXIf) ? Outcome::Turned : Outcome::Decoded;
}

bool encode_into(png_structp png, png_infop info, const cv::Mat& img, int compression_level,
                 std::vector<unsigned char>& out, std::vector<png_bytep>& rows) {
  if (setjmp(png_jmpbuf(png))) return false;
  png_set_write_fn(png, &out, write_to_memory, flush_nothing);
  // PngEncoder::write: a level given means zlib's default strategy; none, OpenCV's quick choice.
  if (compression_level >= 0) {
    png_set_compression_level(png, compression_level);
    png_set_compression_strategy(png, Z_DEFAULT_STRATEGY);
  } else {
    png_set_filter(png, PNG_FILTER_TYPE_BASE, PNG_FILTER_SUB);
    png_set_compression_level(png, Z_BEST_SPEED);
    png_set_compression_strategy(png, Z_RLE);
  }
  const int colour_type = img.channels() == 1   ? PNG_COLOR_TYPE_GRAY
                          : img.channels() == 3 ? PNG_COLOR_TYPE_RGB
                                                : PNG_COLOR_TYPE_RGB_ALPHA;
  png_set_IHDR(png, info, png_uint_32(img.cols), png_uint_32(img.rows), img.depth() == CV_8U ? 8 : 16, colour_type,
               PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  png_write_info(png, info);
  png_set_bgr(png);
  png_set_swap(png);
  for (int y = 0; y < img.rows; ++y) rows[size_t(y)] = const_cast<png_bytep>(img.ptr(y));
  png_write_image(png, rows.data());
  png_write_end(png, info);
  return true;
}

}  // namespace

std::optional<cv::Mat> decode_png(const unsigned char* bytes, size_t size, int flags, std::string& complaints) {
  if (flags != cv::IMREAD_UNCHANGED && flags != cv::IMREAD_GRAYSCALE && flags != cv::IMREAD_COLOR)
    throw std::invalid_argument("decode_png: flags must be IMREAD_UNCHANGED, IMREAD_GRAYSCALE or IMREAD_COLOR");
  png_structp png = png_create_read_struct(PNG_LIBPNG_VER_STRING, &complaints, on_error, on_warning);
  if (!png) return cv::Mat();
  png_infop info = png_create_info_struct(png);
  if (!info) {
    png_destroy_read_struct(&png, nullptr, nullptr);
    return cv::Mat();
  }
  MemoryReader reader{bytes, size, 0};
  cv::Mat img;
  std::vector<png_bytep> rows;
  // The header's size is checked against the limits before decoding; the rows' pointers are
  // reserved here, outside the setjmp frame (at most the limit's side).
  if (size >= 24) rows.resize(std::min<size_t>(png_get_uint_32(bytes + 20), size_t(1) << 20));
  Outcome outcome = Outcome::Refused;
  if (rows.size() > 0) outcome = decode_into(png, info, reader, flags, img, rows);
  else complaints += complaints.empty() ? "no PNG header with a height" : "; no PNG header with a height";
  png_destroy_read_struct(&png, &info, nullptr);
  if (outcome == Outcome::Turned) return std::nullopt;
  if (outcome == Outcome::Refused) return cv::Mat();
  return img;
}

std::vector<unsigned char> encode_png(const cv::Mat& img, int compression_level) {
  if (img.empty() || (img.depth() != CV_8U && img.depth() != CV_16U) ||
      (img.channels() != 1 && img.channels() != 3 && img.channels() != 4))
    throw std::invalid_argument("encode_png: an 8- or 16-bit image of 1, 3 or 4 channels");
  compression_level = compression_level < 0 ? -1 : std::min(compression_level, 9);
  std::string complaints;
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, &complaints, on_error, on_warning);
  if (!png) throw std::runtime_error("encode_png: libpng could not start");
  png_infop info = png_create_info_struct(png);
  std::vector<unsigned char> out;
  std::vector<png_bytep> rows(size_t(img.rows));
  const bool ok = info && encode_into(png, info, img, compression_level, out, rows);
  png_destroy_write_struct(&png, &info);
  if (!ok) throw std::runtime_error("encode_png: " + complaints);
  return out;
}

}  // namespace beamgrasp::io
