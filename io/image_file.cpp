#include "io/image_file.hpp"

#include <array>
#include <cstdio>
#include <fstream>
#include <mutex>
#include <unistd.h>
#include <vector>

#include <opencv2/imgcodecs.hpp>  // the IMREAD_* flags; decoding is png_codec or the plugin

#include "base/error.hpp"
#include "io/input_file.hpp"
#include "io/limits.hpp"
#include "io/opencv_plugin.hpp"
#include "io/png_codec.hpp"
#include "io/output_folder.hpp"

namespace beamgrasp::io {

namespace fs = std::filesystem;

namespace {

// Reads bytes at any offset of the file (a JPEG's size marker may sit megabytes in, after
// comment and metadata segments).
class ByteSource {
 public:
  explicit ByteSource(const fs::path& file) : in_(file, std::ios::binary) {
    if (in_) {
      in_.seekg(0, std::ios::end);
      size_ = std::uint64_t(in_.tellg());
    }
  }
  bool ok() const { return bool(in_); }
  std::uint64_t size() const { return size_; }
  // `n` bytes at `offset`, or empty when the file is shorter.
  std::vector<unsigned char> at(std::uint64_t offset, size_t n) {
    if (offset + n > size_) return {};
    std::vector<unsigned char> b(n);
    in_.clear();
    in_.seekg(std::streamoff(offset));
    in_.read(reinterpret_cast<char*>(b.data()), std::streamsize(n));
    if (size_t(in_.gcount()) != n) return {};
    return b;
  }

 private:
  std::ifstream in_;
  std::uint64_t size_ = 0;
};

std::uint32_t be32(const unsigned char* p) { return (std::uint32_t(p[0]) << 24) | (p[1] << 16) | (p[2] << 8) | p[3]; }
std::uint32_t be16(const unsigned char* p) { return (std::uint32_t(p[0]) << 8) | p[1]; }
std::uint32_t le16(const unsigned char* p) { return std::uint32_t(p[0]) | (std::uint32_t(p[1]) << 8); }
std::uint32_t le32u(const unsigned char* p) {
  return std::uint32_t(p[0]) | (p[1] << 8) | (p[2] << 16) | (std::uint32_t(p[3]) << 24);
}
std::int32_t le32(const unsigned char* p) { return std::int32_t(le32u(p)); }

cv::Size checked(std::int64_t w, std::int64_t h) {
  // Larger than an int: report it at the limit's edge so the caller refuses it.
  const auto clamp = [](std::int64_t v) { return int(std::min<std::int64_t>(v, std::int64_t(1) << 30)); };
  return cv::Size(clamp(w), clamp(h));
}

std::optional<cv::Size> png_size(ByteSource& f) {
  static const unsigned char sig[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  const auto b = f.at(0, 24);
  if (b.size() < 24 || !std::equal(sig, sig + 8, b.begin()) || std::string(b.begin() + 12, b.begin() + 16) != "IHDR")
    return std::nullopt;
  return checked(be32(&b[16]), be32(&b[20]));
}

// Walks the segments to the first start-of-frame marker, wherever it is in the file.
std::optional<cv::Size> jpeg_size(ByteSource& f) {
  std::uint64_t i = 2;
  for (int segments = 0; segments < 100000; ++segments) {
    auto b = f.at(i, 2);
    if (b.size() < 2 || b[0] != 0xff) return std::nullopt;
    const unsigned char marker = b[1];
    if (marker == 0xff) { ++i; continue; }  // fill byte
    if (marker == 0xd8 || (marker >= 0xd0 && marker <= 0xd7) || marker == 0x01) { i += 2; continue; }
    const bool sof = marker >= 0xc0 && marker <= 0xcf && marker != 0xc4 && marker != 0xc8 && marker != 0xcc;
    if (sof) {
      const auto h = f.at(i, 9);
      if (h.size() < 9) return std::nullopt;
      return checked(be16(&h[7]), be16(&h[5]));
    }
    if (marker == 0xd9 || marker == 0xda) return std::nullopt;  // the end, or scan data before any frame
    const auto len = f.at(i + 2, 2);
    if (len.size() < 2 || be16(len.data()) < 2) return std::nullopt;
    i += 2 + be16(len.data());
  }
  return std::nullopt;
}

std::optional<cv::Size> pnm_size(ByteSource& f) {
  const auto b = f.at(0, std::min<std::uint64_t>(f.size(), 4096));
  size_t i = 2;
  std::int64_t v[2] = {0, 0};
  for (int k = 0; k < 2; ++k) {
    for (;;) {  // whitespace and comments
      while (i < b.size() && std::isspace(b[i])) ++i;
      if (i < b.size() && b[i] == '#') {
        while (i < b.size() && b[i] != '\n') ++i;
        continue;
      }
      break;
    }
    if (i >= b.size() || !std::isdigit(b[i])) return std::nullopt;
    while (i < b.size() && std::isdigit(b[i]) && v[k] < (std::int64_t(1) << 40)) v[k] = 10 * v[k] + (b[i++] - '0');
  }
  return checked(v[0], v[1]);
}

std::optional<cv::Size> bmp_size(ByteSource& f) {
  const auto b = f.at(0, 26);
  if (b.size() < 26) return std::nullopt;
  const std::int64_t w = le32(&b[18]), h = le32(&b[22]);
  return checked(w < 0 ? -w : w, h < 0 ? -h : h);
}

// The first image file directory's ImageWidth (256) and ImageLength (257): what the decoder reads.
std::optional<cv::Size> tiff_size(ByteSource& f) {
  const auto h = f.at(0, 8);
  if (h.size() < 8) return std::nullopt;
  const bool le = h[0] == 'I';
  const auto u16 = [&](const unsigned char* p) { return le ? le16(p) : be16(p); };
  const auto u32 = [&](const unsigned char* p) { return le ? le32u(p) : be32(p); };
  const std::uint32_t ifd = u32(&h[4]);
  const auto count_bytes = f.at(ifd, 2);
  if (count_bytes.size() < 2) return std::nullopt;
  const std::uint32_t n = u16(count_bytes.data());
  const auto entries = f.at(std::uint64_t(ifd) + 2, size_t(n) * 12);
  if (entries.size() < size_t(n) * 12) return std::nullopt;
  std::int64_t w = -1, len = -1;
  for (std::uint32_t e = 0; e < n; ++e) {
    const unsigned char* p = &entries[size_t(e) * 12];
    const std::uint32_t tag = u16(p), type = u16(p + 2);
    const std::int64_t value = type == 3 ? std::int64_t(u16(p + 8)) : type == 4 ? std::int64_t(u32(p + 8)) : -1;
    if (tag == 256) w = value;
    if (tag == 257) len = value;
  }
  if (w < 0 || len < 0) return std::nullopt;
  return checked(w, len);
}

// RIFF "WEBP" with a VP8 (lossy), VP8L (lossless) or VP8X (extended) first chunk.
std::optional<cv::Size> webp_size(ByteSource& f) {
  const auto b = f.at(0, 30);
  if (b.size() < 30) return std::nullopt;
  const std::string chunk(b.begin() + 12, b.begin() + 16);
  if (chunk == "VP8 ") return checked(le16(&b[26]) & 0x3fff, le16(&b[28]) & 0x3fff);
  if (chunk == "VP8L" && b[20] == 0x2f) {
    const std::uint32_t bits = le32u(&b[21]);
    return checked((bits & 0x3fff) + 1, ((bits >> 14) & 0x3fff) + 1);
  }
  if (chunk == "VP8X") {
    const auto u24 = [&](size_t k) { return std::int64_t(b[k]) | (std::int64_t(b[k + 1]) << 8) | (std::int64_t(b[k + 2]) << 16); };
    return checked(u24(24) + 1, u24(27) + 1);
  }
  return std::nullopt;
}

// The formats whose header we read, recognised by their signature as the decoders recognise them.
enum class Format { Png, Jpeg, Pnm, Bmp, Tiff, Webp, Other };

Format format_of(ByteSource& f) {
  const auto b = f.at(0, std::min<std::uint64_t>(f.size(), 16));
  const auto starts = [&](std::initializer_list<unsigned char> sig) {
    return b.size() >= sig.size() && std::equal(sig.begin(), sig.end(), b.begin());
  };
  if (starts({0x89, 'P', 'N', 'G'})) return Format::Png;
  if (starts({0xff, 0xd8})) return Format::Jpeg;
  if (b.size() >= 2 && b[0] == 'P' && b[1] >= '1' && b[1] <= '6') return Format::Pnm;
  if (starts({'B', 'M'})) return Format::Bmp;
  if (starts({'I', 'I', 42, 0}) || starts({'M', 'M', 0, 42})) return Format::Tiff;
  if (b.size() >= 12 && starts({'R', 'I', 'F', 'F'}) && std::string(b.begin() + 8, b.begin() + 12) == "WEBP")
    return Format::Webp;
  return Format::Other;
}

std::string printable(std::string text) {
  for (char& c : text)
    if (c == '\n' || c == '\r') c = ' ';
    else if (static_cast<unsigned char>(c) < 0x20 || static_cast<unsigned char>(c) >= 0x7f) c = '?';
  while (!text.empty() && text.back() == ' ') text.pop_back();
  return text;
}

// The plugin's decoders (libjpeg, libtiff...) write their complaints straight to stderr; decoding
// is not on a hot path (captures are PNG, read by png_codec without this), so one decode at a time
// with stderr sent to a file.
std::mutex decode_mutex;

cv::Mat plugin_decode_capturing_stderr(const fs::path& file, int flags, std::string& complaints, const std::string& key) {
  std::lock_guard<std::mutex> lock(decode_mutex);
  std::FILE* sink = std::tmpfile();
  const int saved = sink ? ::dup(2) : -1;
  if (saved >= 0) {
    std::fflush(stderr);
    ::dup2(::fileno(sink), 2);
  }
  cv::Mat img;
  try {
    img = opencv_plugin::imread(file, flags, complaints, key);
  } catch (...) {
    if (saved >= 0) ::dup2(saved, 2), ::close(saved);
    if (sink) std::fclose(sink);
    throw;
  }
  if (saved >= 0) {
    std::fflush(stderr);
    ::dup2(saved, 2);
    ::close(saved);
    std::rewind(sink);
    char buf[512];
    size_t n;
    std::string text;
    while ((n = std::fread(buf, 1, sizeof buf, sink)) > 0 && text.size() < 4096) text.append(buf, n);
    text = printable(text);
    if (!text.empty()) complaints = complaints.empty() ? text : complaints + "; " + text;
  }
  if (sink) std::fclose(sink);
  return img;
}

// PNG by libpng here; any other format, or a PNG that imread would turn, by OpenCV's plugin.
cv::Mat decode(const fs::path& file, int flags, std::string& complaints, const std::string& key) {
  const bool plain_flags = flags == cv::IMREAD_UNCHANGED || flags == cv::IMREAD_GRAYSCALE || flags == cv::IMREAD_COLOR;
  ByteSource source(file);
  if (plain_flags && format_of(source) == Format::Png) {
    const std::vector<unsigned char> bytes = source.at(0, size_t(source.size()));
    std::optional<cv::Mat> img = decode_png(bytes.data(), bytes.size(), flags, complaints);
    complaints = printable(complaints);
    if (img) return *img;
    complaints.clear();
  }
  return plugin_decode_capturing_stderr(file, flags, complaints, key);
}

}  // namespace

std::optional<cv::Size> image_header_size(const fs::path& file) {
  ByteSource f(file);
  if (!f.ok()) return std::nullopt;
  switch (format_of(f)) {
    case Format::Png: return png_size(f);
    case Format::Jpeg: return jpeg_size(f);
    case Format::Pnm: return pnm_size(f);
    case Format::Bmp: return bmp_size(f);
    case Format::Tiff: return tiff_size(f);
    case Format::Webp: return webp_size(f);
    case Format::Other: return std::nullopt;
  }
  return std::nullopt;
}

void check_image_path(const fs::path& file, const std::string& key) { require_regular_file(file, "image file", key); }

cv::Mat read_image_file(const fs::path& file, int flags, const std::string& key) {
  check_image_path(file, key);
  std::error_code ec;
  const auto bytes = fs::file_size(file, ec);
  if (!ec && std::int64_t(bytes) > limits::kMaxImageFileBytes)
    throw InputError(file.string(), "image file is " + std::to_string(bytes >> 20) + " MiB, over the limit of " +
                                        std::to_string(limits::kMaxImageFileBytes >> 20) + " MiB (" + key + ")");
  // The size is known before decoding, or the file is not decoded at all: a format whose header
  // is not read here (or a header too short to say) could allocate anything.
  const std::optional<cv::Size> size = image_header_size(file);
  if (!size)
    throw InputError(file.string(), "not an image whose size can be read before decoding (" + key +
                                        "): the formats taken are PNG, JPEG, TIFF, BMP, PNM (P1-P6) and WebP");
  {
    const std::int64_t pixels = std::int64_t(size->width) * size->height;
    if (size->width <= 0 || size->height <= 0)
      throw InputError(file.string(), "image header declares an empty image (" + key + ")");
    if (size->width > limits::kMaxImageSide || size->height > limits::kMaxImageSide ||
        pixels > limits::kMaxImagePixels)
      throw InputError(file.string(), "image header declares " + std::to_string(size->width) + "x" +
                                          std::to_string(size->height) + ", over the limit of " +
                                          std::to_string(limits::kMaxImageSide) + " px a side and " +
                                          std::to_string(limits::kMaxImagePixels) + " pixels (" + key + ")");
  }
  std::string complaints;
  cv::Mat img = decode(file, flags, complaints, key);
  if (img.empty())
    throw InputError(file.string(),
                     "cannot decode image (" + key + ")" + (complaints.empty() ? "" : ": " + complaints));
  // A decoder that met the end of the data early fills the rest and warns: the image is not the
  // one taken, so it is bad input (libpng's benign warnings, an sRGB profile's, pass).
  for (const char* truncated : {"Premature end", "Corrupt JPEG", "truncated", "Truncated", "Read Error", "CRC error"})
    if (complaints.find(truncated) != std::string::npos)
      throw InputError(file.string(), "image data is damaged or cut short (" + key + "): " + complaints);
  const bool as_declared = img.cols == size->width && img.rows == size->height;
  const bool turned = img.cols == size->height && img.rows == size->width;  // EXIF orientation applied
  if (!as_declared && !turned)
    throw InputError(file.string(), "decoded as " + std::to_string(img.cols) + "x" + std::to_string(img.rows) +
                                        " where its header declares " + std::to_string(size->width) + "x" +
                                        std::to_string(size->height) + " (" + key + ")");
  return img;
}

void write_png_file(const fs::path& file, const cv::Mat& img, int compression_level) {
  if (img.empty()) throw InputError(shown_path(file), "no image data to write");
  std::vector<unsigned char> bytes;
  try {
    bytes = encode_png(img, compression_level);
  } catch (const std::exception& e) {
    throw InputError(shown_path(file), std::string("cannot encode the image as PNG: ") + e.what());
  }
  write_file_atomically(file, std::string(bytes.begin(), bytes.end()));
}

}  // namespace beamgrasp::io
