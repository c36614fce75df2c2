// Silhouettes on a background that is not the paper's black pad: a blue turntable, a grey wall, a
// green cloth, or several of them in one image. The background is learnt per view as a few
// colours (k-means over the image border and over any pixels other views prove empty), each
// with a shading range, so that a shadow or a fold of the same cloth (the same chromaticity,
// darker) is background too. What no background colour explains is object; GrabCut (OpenCV)
// then settles the boundary between the two, seeded by that classification and, where it is
// given, by what the other views' carve proves empty.
//
// The test per colour is Horprasert's: a pixel I against a background colour E has a brightness
// ratio a = (I . E) / |E|^2 and a chromatic distortion |I - a E|. A shadow changes a, not the
// distortion; an object of another hue changes the distortion. A dark colour (the black strips
// at a frame's edge, a black cloth) has no chromaticity to speak of and is tested by its distance.
#pragma once

#include <string>
#include <vector>

#include <opencv2/core.hpp>

namespace beamgrasp {

struct ColourBackgroundSettings {
  int colours = 6;                 // k-means clusters over the samples
  double min_colour_share = 0.02;  // a cluster holding fewer of the samples is not background (the object at the border)
  int border_px = 0;               // the border band sampled; 0: max(4, the image's shorter side / 50)
  double chroma_sigmas = 4.0;      // a pixel's distortion within this many of its colour's RMS
  double min_chroma_share = 0.03;  // ... and never a tighter limit than this share of |E|
  double darkest_shading = 0.3;    // a shadow as dark as this share of its colour is still it
  double brightest_shading = 0.1;  // ... and as bright as 1 + this + 4 sigmas of the samples' ratio
  double dark_norm = 52.0;         // |E| under this (grey about 30): a dark colour, tested by distance
  double dark_sigmas = 5.0;        // ... within this many (per channel, sigma at least 4 levels)
  // Pixels other views prove empty join the samples this far from what they do not prove: the
  // larger of the two, in px.
  int min_sample_distance_px = 10;
  double sample_distance_share = 0.03;  // of the image's diagonal
  int grabcut_iterations = 2;      // 0: the classification as it is
  int grabcut_reach_px = 10;       // GrabCut decides within this distance of the classified boundary
};

struct BackgroundColour {
  cv::Vec3f mean;        // BGR
  cv::Vec3f sigma;       // per channel
  float ratio_sigma = 0; // the samples' brightness ratio's spread
  float chroma_rms = 0;  // the samples' chromatic distortion, RMS
  double share = 0;      // of the samples
  bool dark = false;
};

struct BackgroundModel {
  std::vector<BackgroundColour> colours;
  long samples = 0;
};

// The colours of the pixels `where` marks (8-bit, non-zero), at most ~20,000 of them (an even
// subsample), clustered deterministically. An empty model when there are too few samples.
BackgroundModel learn_background(const cv::Mat& bgr, const cv::Mat& where, const ColourBackgroundSettings& s);
// The image's border band, as learn_background samples it.
cv::Mat border_band(cv::Size size, const ColourBackgroundSettings& s);

// 8-bit, 255 where some colour of `model` explains the pixel (background).
cv::Mat background_pixels(const cv::Mat& bgr, const BackgroundModel& model, const ColourBackgroundSettings& s);

// Whether the image looks like the paper's rig: most of its border darker than `dark_level` grey.
bool border_looks_dark(const cv::Mat& grey, double dark_level, double share = 0.6);

struct ColourSegmentation {
  BackgroundModel model;
  cv::Mat explained;   // background_pixels of the image
  cv::Mat object;      // 8-bit, 255 object: before filling enclosed regions
};

// The object where no background colour explains the image, GrabCut-refined. `proven_empty`
// (optional, 8-bit): pixels other views prove empty; those well away from the rest join the
// samples, and those the model explains are GrabCut's certain background (the others only its
// probable background: GrabCut's own colour models decide them). Small specks (under `min_area` px, or under 1% of
// the largest region) are dropped.
ColourSegmentation segment_by_colour(const cv::Mat& bgr, const ColourBackgroundSettings& s, double min_area,
                                     const cv::Mat& proven_empty = cv::Mat());

}  // namespace beamgrasp
