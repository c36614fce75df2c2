// Resource limits on every input, stated once (the README's "Limits" lists them). A request over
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
inline constexpr std::int64_t kMaxMeshFileBytes = 512ll << 20;   // a mesh file on disk
inline constexpr std::int64_t kMaxMeshTriangles = 4'000'000;
inline constexpr std::int64_t kMaxMeshVertices = 4'000'000;

}  // namespace beamgrasp::io::limits
