// Reading one image file as untrusted input: the size is read from the header and checked against
// the limits before anything is decoded (a 100000 x 100000 header, or a small zlib bomb, is refused
// without allocating it), a decoder's own complaints (libpng writes to stderr) become part of the
// error message instead of lines printed before it, and every failure names the file.
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

namespace beamgrasp::io {

// Width and height as the file's header declares them, for PNG, JPEG (its first frame marker,
// wherever it is), PNM (P1-P6), BMP, TIFF (the first directory) and WebP; nullopt for another format
// or a header too short to say (read_image_file refuses those).
std::optional<cv::Size> image_header_size(const std::filesystem::path& file);

// That `file` is there to read: a regular file, not a folder or missing. `key` names where it was
// referenced. Throws InputError. (read_image_file checks this first; a reader that only needs the
// file to be present calls it alone.)
void check_image_path(const std::filesystem::path& file, const std::string& key);

// Decodes `file` as cv::imread would with `flags`, after the checks above: PNG by png_codec, any
// other format through OpenCV's plugin (io/opencv_plugin.hpp). `key` names where the file was
// referenced (e.g. "views[2].image") and appears in every message. Throws InputError.
cv::Mat read_image_file(const std::filesystem::path& file, int flags, const std::string& key);

// Encodes `img` as PNG (io::encode_png: the bytes cv::imwrite would write, at zlib's
// `compression_level` 0-9, or OpenCV's quick default for -1) and writes it through
// io::write_file_atomically, so a full disk is an InputError naming the file and why.
void write_png_file(const std::filesystem::path& file, const cv::Mat& img, int compression_level = -1);

}  // namespace beamgrasp::io
