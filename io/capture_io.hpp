// Reading and writing capture folders exactly as shared/spec/capture-format.md says.
#pragma once

#include <filesystem>
#include <functional>
#include <string>

#include <nlohmann/json.hpp>

#include "engine/core/capture.hpp"

namespace beamgrasp::io {

struct ReadOptions {
  bool decode_images = true;        // false: validate capture.json and file presence only
  bool decode_laser_frames = true;  // false: leave the frames' images for load_laser_frame (streaming)
};

// The capture's `camera` block (also the calibration file's); errors name `path`.
CameraModel read_camera(const nlohmann::json& j, const std::string& path);
// That a camera's K describes a pinhole (focal lengths and principal point within io/limits.hpp,
// upper triangular): InputError naming `path`.K otherwise.
void check_intrinsics(const CameraModel& cam, const std::string& path);
// The part of that check that needs no image size (focal lengths, skew, the triangular shape), for
// a K read before its image (an import's parameter file): InputError naming `where`.
void check_pinhole_matrix(const Eigen::Matrix3d& K, const std::string& where);
nlohmann::json camera_json(const CameraModel& cam);

// `rel` as a path inside the capture `folder`; refuses (InputError naming `key`) an absolute path,
// a '..' escape, or a symbolic link that leads out of the folder.
std::filesystem::path resolve_in_capture(const std::filesystem::path& folder, const std::string& rel,
                                         const std::string& key);

// Reads and validates a capture folder. Throws InputError naming the key or file at fault.
Capture read_capture(const std::filesystem::path& folder, const ReadOptions& options = {});
// The same checks on a parsed capture.json whose paths are relative to `folder`.
Capture capture_from_json(const nlohmann::json& j, const std::filesystem::path& folder, const ReadOptions& options = {});

// Decodes laser frame `index` of a capture read without its frames, with the same checks as
// read_capture (exists, decodes, 8-bit BGR, the camera's size); throws InputError naming the file.
cv::Mat load_laser_frame(const std::filesystem::path& folder, const Capture& capture, size_t index);

// read(i) for i in [0, n) on every core (decoding the images is most of reading a capture), the
// results in order. Where several fail, the lowest index's error is thrown: the one reading them
// in order would have met first.
std::vector<View> read_in_parallel(size_t n, const std::function<View(size_t)>& read);

// Writes `capture` to `folder` as a whole (io/output_folder.hpp): an existing folder is replaced
// only when it is a capture (holds capture.json) or empty, and only once the new one is complete. Images are written
// from the in-memory cv::Mat fields under their *_file names (defaults are filled in when empty).
// Files under truth/ other than images (the truth mesh) are written by `extra_files`, called with
// the temporary folder before the rename.
void write_capture(const Capture& capture, const std::filesystem::path& folder,
                   const std::function<void(const std::filesystem::path&)>& extra_files = {});

}  // namespace beamgrasp::io
