// A pad that looks like a real photograph's background, for tests that need the truth: a
// coloured cloth (any uniform colour, not the paper's black) with folds (darker and lighter bands
// of the same colour) and a soft shadow beside the object, laid over a rendered view. The object's
// pixels keep the rendering's grey; the anti-aliased rim keeps the object's share of its light.
#pragma once

#include <opencv2/core.hpp>

namespace beamgrasp::sim {

struct PadLook {
  cv::Vec3d colour{0.80, 0.45, 0.40};  // BGR reflectance of the cloth (a blue)
  double light = 210.0;                // grey levels of a reflectance-1 cloth, unshaded
  int folds = 3;                       // straight folds across the view, seeded
  double fold_depth = 0.35;            // a fold's valley is this much darker (its crest half that brighter)
  double fold_width_px = 18.0;
  double shadow = 0.55;                // the soft shadow's darkest share, beside the object
  double shadow_px = 10.0;             // its fall-off
  cv::Point2d shadow_offset_px{5, 7};  // away from the light
  double noise_sigma = 2.0;            // grey levels, seeded
  double pad_level = 9.0;              // the black pad's grey in the rendering: light above it near the object is the object's
};

// `grey` (8-bit, a rendered view on the black pad) with the pad outside `object_mask` (8-bit, the
// exact mask) made the cloth: 8-bit BGR. Deterministic in `seed`.
cv::Mat dress_pad(const cv::Mat& grey, const cv::Mat& object_mask, const PadLook& look, unsigned seed);

}  // namespace beamgrasp::sim
