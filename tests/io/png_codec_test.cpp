// io::decode_png and io::encode_png against OpenCV's imgcodecs, the specification they replace:
// the same pixels as cv::imdecode for every PNG colour type, bit depth and interlacing, and the
// same bytes as cv::imencode. And the plugin that keeps imgcodecs out of the process until a
// format other than PNG needs it (tests/robot/video_camera_test.cpp: videoio, for cameras).
#include <gtest/gtest.h>

#include <csetjmp>
#include <filesystem>
#include <fstream>

#include <png.h>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "base/error.hpp"
#include "io/image_file.hpp"
#include "io/opencv_plugin.hpp"
#include "io/png_codec.hpp"

namespace fs = std::filesystem;
using namespace beamgrasp;

namespace {

std::vector<unsigned char> file_bytes(const fs::path& f) {
  std::ifstream in(f, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

bool same_pixels(const cv::Mat& a, const cv::Mat& b) {
  return a.type() == b.type() && a.size() == b.size() && cv::norm(a, b, cv::NORM_INF) == 0;
}

// A PNG of any colour type, bit depth and interlacing, written by libpng itself: cv::imencode
// writes only 8/16-bit gray, RGB and RGBA, so the palette, gray-alpha, tRNS and low-bit cases a
// user's files may hold are made here. Samples are seeded noise.
struct PngSpec {
  int colour_type;
  int bit_depth;
  bool interlaced = false;
  bool transparency = false;  // a tRNS chunk
};

void write_to(png_structp png, png_bytep data, size_t n) {
  auto* out = static_cast<std::vector<unsigned char>*>(png_get_io_ptr(png));
  out->insert(out->end(), data, data + n);
}

std::vector<unsigned char> make_png(const PngSpec& spec, int width, int height, unsigned seed) {
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  png_infop info = png_create_info_struct(png);
  std::vector<unsigned char> out;
  const int channels = spec.colour_type == PNG_COLOR_TYPE_RGB         ? 3
                       : spec.colour_type == PNG_COLOR_TYPE_RGB_ALPHA  ? 4
                       : spec.colour_type == PNG_COLOR_TYPE_GRAY_ALPHA ? 2
                                                                       : 1;
  const size_t row_bytes = (size_t(width) * channels * spec.bit_depth + 7) / 8;
  std::vector<unsigned char> pixels(row_bytes * height);
  cv::RNG rng(seed);
  for (auto& p : pixels) p = static_cast<unsigned char>(rng.uniform(0, 256));
  if (spec.colour_type == PNG_COLOR_TYPE_PALETTE && spec.bit_depth == 8)
    for (auto& p : pixels) p %= 16;  // the palette has 16 entries
  std::vector<png_bytep> rows(height);
  for (int y = 0; y < height; ++y) rows[y] = pixels.data() + y * row_bytes;
  if (setjmp(png_jmpbuf(png))) {
    png_destroy_write_struct(&png, &info);
    ADD_FAILURE() << "libpng could not write the fixture";
    return {};
  }
  png_set_write_fn(png, &out, write_to, nullptr);
  png_set_IHDR(png, info, width, height, spec.bit_depth, spec.colour_type,
               spec.interlaced ? PNG_INTERLACE_ADAM7 : PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT,
               PNG_FILTER_TYPE_DEFAULT);
  png_color palette[16];
  png_byte alpha[16];
  for (int i = 0; i < 16; ++i) {
    palette[i] = {png_byte(i * 16), png_byte(255 - i * 15), png_byte(i * 7)};
    alpha[i] = png_byte(i * 17);
  }
  if (spec.colour_type == PNG_COLOR_TYPE_PALETTE) png_set_PLTE(png, info, palette, 16);
  if (spec.transparency) {
    png_color_16 key{};
    key.gray = key.red = 3;
    key.green = key.blue = 5;
    if (spec.colour_type == PNG_COLOR_TYPE_PALETTE) png_set_tRNS(png, info, alpha, 16, nullptr);
    else png_set_tRNS(png, info, nullptr, 0, &key);
  }
  png_write_info(png, info);
  png_write_image(png, rows.data());
  png_write_end(png, info);
  png_destroy_write_struct(&png, &info);
  return out;
}

}  // namespace

TEST(PngCodec, DecodesEveryColourTypeAndDepthAsOpenCvDoes) {
  const std::vector<PngSpec> specs = {
      {PNG_COLOR_TYPE_GRAY, 1},        {PNG_COLOR_TYPE_GRAY, 2},       {PNG_COLOR_TYPE_GRAY, 4},
      {PNG_COLOR_TYPE_GRAY, 8},        {PNG_COLOR_TYPE_GRAY, 16},      {PNG_COLOR_TYPE_GRAY, 8, false, true},
      {PNG_COLOR_TYPE_GRAY_ALPHA, 8},  {PNG_COLOR_TYPE_GRAY_ALPHA, 16}, {PNG_COLOR_TYPE_RGB, 8},
      {PNG_COLOR_TYPE_RGB, 16},        {PNG_COLOR_TYPE_RGB, 8, false, true}, {PNG_COLOR_TYPE_RGB_ALPHA, 8},
      {PNG_COLOR_TYPE_RGB_ALPHA, 16},  {PNG_COLOR_TYPE_PALETTE, 8},    {PNG_COLOR_TYPE_PALETTE, 8, false, true},
      {PNG_COLOR_TYPE_PALETTE, 4},     {PNG_COLOR_TYPE_RGB, 8, true},  {PNG_COLOR_TYPE_GRAY, 16, true},
  };
  int compared = 0;
  for (size_t k = 0; k < specs.size(); ++k) {
    const std::vector<unsigned char> bytes = make_png(specs[k], 37, 23, unsigned(k + 1));
    ASSERT_FALSE(bytes.empty());
    for (const int flags : {cv::IMREAD_UNCHANGED, cv::IMREAD_GRAYSCALE, cv::IMREAD_COLOR}) {
      const cv::Mat want = cv::imdecode(bytes, flags);
      std::string complaints;
      const auto got = io::decode_png(bytes.data(), bytes.size(), flags, complaints);
      ASSERT_TRUE(got.has_value());
      EXPECT_TRUE(same_pixels(*got, want)) << "colour type " << specs[k].colour_type << ", " << specs[k].bit_depth
                                           << " bits, flags " << flags << ": got type " << got->type() << ", want "
                                           << want.type();
      ++compared;
    }
  }
  EXPECT_EQ(compared, int(specs.size()) * 3);
}

TEST(PngCodec, EncodesTheBytesOpenCvWrites) {
  cv::RNG rng(7);
  for (const int type : {CV_8UC1, CV_8UC3, CV_8UC4, CV_16UC1, CV_16UC3, CV_16UC4}) {
    cv::Mat img(41, 53, type);
    rng.fill(img, cv::RNG::UNIFORM, 0, type == CV_8UC1 || type == CV_8UC3 || type == CV_8UC4 ? 256 : 65536);
    // A smooth half too, where the filters and the run-length strategy matter.
    img(cv::Rect(0, 0, 53, 20)).setTo(cv::Scalar::all(9));
    for (const int level : {-1, 0, 1, 6, 9}) {
      std::vector<unsigned char> want;
      if (level < 0) cv::imencode(".png", img, want);
      else cv::imencode(".png", img, want, {cv::IMWRITE_PNG_COMPRESSION, level});
      EXPECT_EQ(io::encode_png(img, level), want) << "type " << type << ", level " << level;
    }
    // And what it writes reads back as it was.
    const std::vector<unsigned char> bytes = io::encode_png(img);
    std::string complaints;
    EXPECT_TRUE(same_pixels(*io::decode_png(bytes.data(), bytes.size(), cv::IMREAD_UNCHANGED, complaints), img));
  }
  // A view of a larger image (rows not contiguous) encodes as its own pixels.
  cv::Mat big(60, 80, CV_8UC3);
  rng.fill(big, cv::RNG::UNIFORM, 0, 256);
  const cv::Mat part = big(cv::Rect(5, 7, 31, 17));
  std::vector<unsigned char> want;
  cv::imencode(".png", part, want);
  EXPECT_EQ(io::encode_png(part), want);
  EXPECT_THROW(io::encode_png(cv::Mat(4, 4, CV_32FC1)), std::invalid_argument);
  EXPECT_THROW(io::encode_png(cv::Mat(4, 4, CV_8UC2)), std::invalid_argument);
}

TEST(PngCodec, DamagedDataIsRefusedWithLibpngsReason) {
  cv::Mat img(30, 30, CV_8UC3, cv::Scalar(10, 200, 30));
  cv::circle(img, {15, 15}, 9, cv::Scalar(250, 0, 0), -1);
  const std::vector<unsigned char> bytes = io::encode_png(img, 9);
  std::string complaints;
  // Cut short in the image data: libpng runs out of bytes.
  const auto cut = io::decode_png(bytes.data(), bytes.size() - 20, cv::IMREAD_COLOR, complaints);
  ASSERT_TRUE(cut.has_value());
  EXPECT_TRUE(cut->empty());
  EXPECT_NE(complaints.find("Read Error"), std::string::npos) << complaints;
  // A flipped bit in the header's checksum: the chunk's CRC no longer matches.
  std::vector<unsigned char> flipped = bytes;
  flipped[30] ^= 0x10;
  complaints.clear();
  const auto bad = io::decode_png(flipped.data(), flipped.size(), cv::IMREAD_COLOR, complaints);
  ASSERT_TRUE(bad.has_value());
  EXPECT_TRUE(bad->empty());
  EXPECT_NE(complaints.find("CRC error"), std::string::npos) << complaints;
  // Not a PNG at all.
  const unsigned char junk[40] = {1, 2, 3};
  complaints.clear();
  EXPECT_TRUE(io::decode_png(junk, sizeof junk, cv::IMREAD_UNCHANGED, complaints)->empty());
  EXPECT_FALSE(complaints.empty());
  EXPECT_THROW(io::decode_png(bytes.data(), bytes.size(), cv::IMREAD_ANYDEPTH, complaints), std::invalid_argument);
}

// Each ctest case is a process of its own, so what this one loads is its own doing.
TEST(OpenCvPlugin, APngCaptureLoadsNoPluginAndAnotherFormatLoadsItOnFirstUse) {
  const fs::path dir = fs::temp_directory_path() / "beamgrasp-plugin-test";
  fs::remove_all(dir);
  fs::create_directories(dir);
  cv::Mat img(24, 32, CV_8UC3);
  cv::RNG(3).fill(img, cv::RNG::UNIFORM, 0, 256);
  io::write_png_file(dir / "a.png", img);
  // Run alone (as ctest runs it), nothing else has loaded the plugin.
  const bool loaded_before = io::opencv_plugin::loaded();
  EXPECT_TRUE(same_pixels(io::read_image_file(dir / "a.png", cv::IMREAD_UNCHANGED, "a.png"), img));
  if (!loaded_before) EXPECT_FALSE(io::opencv_plugin::loaded()) << "reading a PNG loaded OpenCV's plugin";

  ASSERT_TRUE(cv::imwrite((dir / "b.ppm").string(), img));
  ASSERT_TRUE(cv::imwrite((dir / "c.jpg").string(), img));
  for (const char* name : {"b.ppm", "c.jpg"})
    for (const int flags : {cv::IMREAD_UNCHANGED, cv::IMREAD_GRAYSCALE, cv::IMREAD_COLOR})
      EXPECT_TRUE(same_pixels(io::read_image_file(dir / name, flags, name), cv::imread((dir / name).string(), flags)))
          << name << ", flags " << flags;
  EXPECT_TRUE(io::opencv_plugin::loaded());
  fs::remove_all(dir);
}
