// Resource limits on every input, stated once (docs/formats.md, "Limits", lists them). A request over
// a limit is refused as bad input (exit 1) naming the limit, before the memory or the time is
// spent: image sizes are read from the file header before decoding, meshes are checked by file
// size before parsing, beam counts from the workspace and beam size before allocation.
#pragma once

#include <cstdint>

namespace beamgrasp::io::limits {

inline constexpr int kMaxImageSide = 16384;                      // pixels, width or height
inline constexpr std::int64_t kMaxImagePixels = 40'000'000;      // width x height
inline constexpr std::int64_t kMaxImageFileBytes = 256ll << 20;  // an image file on disk
inline constexpr int kMaxViews = 256;                            // silhouette views in a capture
inline constexpr int kMaxLaserFrames = 20'000;                   // laser frames in a capture
// What a whole capture may decode to (from capture.json, before any image is read): the views,
// masks and overview, held together (about 6 bytes a pixel once segmented), and the laser frames.
inline constexpr std::int64_t kMaxCaptureViewPixels = 128'000'000;
inline constexpr std::int64_t kMaxCaptureLaserPixels = 6'400'000'000;  // 20,000 frames of 640 x 480
// The laser's lit points per frame and per capture: engine/laser/laser.hpp (the engine counts them).
inline constexpr std::int64_t kMaxMeshFileBytes = 512ll << 20;   // a mesh file on disk
inline constexpr std::int64_t kMaxJsonFileBytes = 64ll << 20;   // capture.json, a calibration, a gripper, an import's text
inline constexpr std::int64_t kMaxMeshTriangles = 4'000'000;
inline constexpr std::int64_t kMaxMeshVertices = 4'000'000;

// Numbers in captures and calibrations: a world coordinate (a workspace corner, a pose's
// translation) within a kilometre of the origin; a focal length of a real lens; a principal point
// within a few image sizes of the image centre.
inline constexpr double kMaxCoordinateMm = 1e6;
inline constexpr double kMinFocalPx = 1.0;
inline constexpr double kMaxFocalPx = 1e6;
inline constexpr double kMaxPrincipalPointOffset = 10.0;  // image widths (or heights) from the centre
// Paths in a capture, as Linux file systems allow them (NAME_MAX, PATH_MAX).
inline constexpr size_t kMaxNameBytes = 255;
inline constexpr size_t kMaxPathBytes = 4095;

}  // namespace beamgrasp::io::limits
