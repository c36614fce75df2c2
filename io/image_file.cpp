#include "io/image_file.hpp"

#include <array>
#include <cstdio>
#include <fstream>
#include <mutex>
#include <unistd.h>
#include <vector>

#include <opencv2/imgcodecs.hpp>

#include "engine/errors.hpp"
#include "io/limits.hpp"

namespace beamgrasp::io {

namespace fs = std::filesystem;

namespace {

std::uint32_t be32(const unsigned char* p) { return (std::uint32_t(p[0]) << 24) | (p[1] << 16) | (p[2] << 8) | p[3]; }
std::uint32_t be16(const unsigned char* p) { return (std::uint32_t(p[0]) << 8) | p[1]; }
std::int32_t le32(const unsigned char* p) {
  return std::int32_t(std::uint32_t(p[0]) | (p[1] << 8) | (p[2] << 16) | (std::uint32_t(p[3]) << 24));
}

std::optional<cv::Size> checked(std::int64_t w, std::int64_t h) {
  // Larger than an int: report it at the limit's edge so the caller refuses it.
  const auto clamp = [](std::int64_t v) { return int(std::min<std::int64_t>(v, std::int64_t(1) << 30)); };
  return cv::Size(clamp(w), clamp(h));
}

std::optional<cv::Size> png_size(const std::vector<unsigned char>& b) {
  static const unsigned char sig[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  if (b.size() < 24 || !std::equal(sig, sig + 8, b.begin()) || std::string(b.begin() + 12, b.begin() + 16) != "IHDR")
    return std::nullopt;
  return checked(be32(&b[16]), be32(&b[20]));
}

std::optional<cv::Size> jpeg_size(const std::vector<unsigned char>& b) {
  if (b.size() < 4 || b[0] != 0xff || b[1] != 0xd8) return std::nullopt;
  size_t i = 2;
  while (i + 9 < b.size()) {
    if (b[i] != 0xff) return std::nullopt;
    const unsigned char marker = b[i + 1];
    if (marker == 0xff) { ++i; continue; }  // fill byte
    const bool sof = marker >= 0xc0 && marker <= 0xcf && marker != 0xc4 && marker != 0xc8 && marker != 0xcc;
    if (sof) return checked(be16(&b[i + 7]), be16(&b[i + 5]));
    i += 2 + be16(&b[i + 2]);
  }
  return std::nullopt;
}

std::optional<cv::Size> pnm_size(const std::vector<unsigned char>& b) {
  if (b.size() < 3 || b[0] != 'P' || b[1] < '1' || b[1] > '6') return std::nullopt;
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

std::optional<cv::Size> bmp_size(const std::vector<unsigned char>& b) {
  if (b.size() < 26 || b[0] != 'B' || b[1] != 'M') return std::nullopt;
  const std::int64_t w = le32(&b[18]), h = le32(&b[22]);
  return checked(w < 0 ? -w : w, h < 0 ? -h : h);
}

// libpng and friends write their complaints straight to stderr; decoding is not on a hot path
// (captures are read one file at a time), so one decode at a time with stderr sent to a file.
std::mutex decode_mutex;

cv::Mat decode_capturing_stderr(const fs::path& file, int flags, std::string& complaints) {
  std::lock_guard<std::mutex> lock(decode_mutex);
  std::FILE* sink = std::tmpfile();
  const int saved = sink ? ::dup(2) : -1;
  if (saved >= 0) {
    std::fflush(stderr);
    ::dup2(::fileno(sink), 2);
  }
  cv::Mat img;
  try {
    img = cv::imread(file.string(), flags);
  } catch (const cv::Exception& e) {
    complaints = e.what();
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
    for (char& c : text)
      if (c == '\n' || c == '\r') c = ' ';
      else if (static_cast<unsigned char>(c) < 0x20 || static_cast<unsigned char>(c) >= 0x7f) c = '?';
    while (!text.empty() && text.back() == ' ') text.pop_back();
    if (!text.empty()) complaints = complaints.empty() ? text : complaints + "; " + text;
  }
  if (sink) std::fclose(sink);
  return img;
}

}  // namespace

std::optional<cv::Size> image_header_size(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) return std::nullopt;
  std::vector<unsigned char> head(1 << 16);
  in.read(reinterpret_cast<char*>(head.data()), std::streamsize(head.size()));
  head.resize(size_t(in.gcount()));
  for (auto parse : {png_size, jpeg_size, pnm_size, bmp_size})
    if (auto s = parse(head)) return s;
  return std::nullopt;
}

void check_image_path(const fs::path& file, const std::string& key) {
  std::error_code ec;
  const auto status = fs::status(file, ec);
  if (fs::is_directory(status)) throw InputError(file.string(), "is a folder, not an image file (" + key + ")");
  if (!fs::exists(status)) throw InputError(file.string(), "file does not exist (" + key + ")");
  if (!fs::is_regular_file(status)) throw InputError(file.string(), "is not a regular file (" + key + ")");
}

cv::Mat read_image_file(const fs::path& file, int flags, const std::string& key) {
  check_image_path(file, key);
  std::error_code ec;
  const auto bytes = fs::file_size(file, ec);
  if (!ec && std::int64_t(bytes) > limits::kMaxImageFileBytes)
    throw InputError(file.string(), "image file is " + std::to_string(bytes >> 20) + " MiB, over the limit of " +
                                        std::to_string(limits::kMaxImageFileBytes >> 20) + " MiB (" + key + ")");
  if (const auto size = image_header_size(file)) {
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
  cv::Mat img = decode_capturing_stderr(file, flags, complaints);
  if (img.empty())
    throw InputError(file.string(),
                     "cannot decode image (" + key + ")" + (complaints.empty() ? "" : ": " + complaints));
  return img;
}

}  // namespace beamgrasp::io
