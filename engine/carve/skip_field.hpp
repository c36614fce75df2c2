// The skip field of a silhouette (kernels/carve_skip.hpp): per 8 x 8 block of the mask padded with
// the off-image class, a lower bound on the chessboard distance to the other class, so the carving
// kernel can skip lattice points whose answer is certain. One pass over the mask, then a two-pass
// chamfer over the blocks (exact for the chessboard metric): well under a millisecond.
#pragma once

#include <opencv2/core.hpp>

#include "engine/core/capture.hpp"
#include "kernels/carve_skip.hpp"

namespace beamgrasp {

struct SkipFieldImage {
  cv::Mat dist;      // CV_32F, one per block
  int block = 8, block_shift = 3;
  int pad = 0;
  double disc_r2 = 0;
  double lipschitz_px = 0;
  kernels::SkipField field() const;
};

SkipFieldImage make_skip_field(const cv::Mat& mask, OutsideImage outside, const kernels::ProjectionCamera& cam,
                               int pad = 32);

}  // namespace beamgrasp
