// PNG through libpng itself, with the transforms OpenCV's imgcodecs applies: the same pixels as
// cv::imread and the same bytes as cv::imencode (tests/io/png_codec_test.cpp compares both).
//
// Why not cv::imread: Debian's imgcodecs links GDAL, GDCM, OpenEXR and more, about 120 shared
// libraries that a process maps and relocates before it does any work (40 MB resident, with
// videoio 60 MB). Captures are PNG, so reading and writing them needs only libpng; the other
// formats go through io/opencv_plugin.hpp, loaded on first use.
#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

namespace beamgrasp::io {

// Decodes PNG `bytes` as cv::imread would with `flags`, one of cv::IMREAD_UNCHANGED (the file's
// depth and channels, BGR(A) order), cv::IMREAD_GRAYSCALE (8-bit gray) or cv::IMREAD_COLOR (8-bit
// BGR); any other flags throw std::invalid_argument. Returns an empty Mat when libpng refuses the
// data, with its messages in `complaints` (its warnings are added there too, never printed).
// Returns nullopt for a PNG that cv::imread would turn by its EXIF orientation (an eXIf chunk):
// decode that one through the plugin.
std::optional<cv::Mat> decode_png(const unsigned char* bytes, size_t size, int flags, std::string& complaints);

// The PNG cv::imencode(".png", img, bytes, params) writes: with `compression_level` -1, its default
// (zlib level 1, the run-length strategy, the Sub filter); with 0 to 9, that zlib level
// (IMWRITE_PNG_COMPRESSION). `img`: 8- or 16-bit, 1, 3 (BGR) or 4 (BGRA) channels; another throws
// std::invalid_argument.
std::vector<unsigned char> encode_png(const cv::Mat& img, int compression_level = -1);

}  // namespace beamgrasp::io
