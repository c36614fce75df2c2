// Reading and writing capture folders exactly as shared/spec/capture-format.md says.
#pragma once

#include <filesystem>
#include <functional>

#include "engine/capture.hpp"

namespace beamgrasp::io {

struct ReadOptions {
  bool decode_images = true;  // false: validate capture.json and file presence only
};

// Reads and validates a capture folder. Throws InputError naming the key or file at fault.
Capture read_capture(const std::filesystem::path& folder, const ReadOptions& options = {});

// Writes `capture` to `folder` atomically: everything goes to a temporary sibling folder, which is
// renamed to `folder` when complete (an existing folder is replaced only then). Images are written
// from the in-memory cv::Mat fields under their *_file names (defaults are filled in when empty).
// Files under truth/ other than images (the truth mesh) are written by `extra_files`, called with
// the temporary folder before the rename.
void write_capture(const Capture& capture, const std::filesystem::path& folder,
                   const std::function<void(const std::filesystem::path&)>& extra_files = {});

}  // namespace beamgrasp::io
