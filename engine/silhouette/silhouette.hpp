// II.D Silhouettes: edges (mean filter, Sobel, threshold), boundary following (findContours) and
// fill (drawContours), with OpenCV.
//
// Beyond the paper:
// - The boundary is placed where the image crosses the mid-level between the pad and the object
//   beside it, not at the outside of the edge band. The mean filter and Sobel spread each step over
//   a band 3-5 px wide, and the paper's fill takes its outer contour, so its silhouette sits 1-3 px
//   outside the object: every model and grasp built on it is 1-2 mm too wide. Within `band_px` of
//   the filled edge region's boundary, a pixel is object when its grey exceeds
//   B + max((M - B) / 2, c / 2), with B the local pad level (the mean of the pad pixels around it),
//   M the brightest pixel of its 3 x 3 neighbourhood (the object level beside the boundary, taken
//   locally so that uneven lighting, dark faces and highlights each get their own mid-level) and c
//   a contrast floor above the pad's noise. On a box-filtered (anti-aliased) edge that is the
//   pixel whose coverage exceeds one half: the boundary is unbiased to a fraction of a pixel.
// - A region enclosed by an inner contour that looks like the pad (its median grey within
//   `background_tolerance` of the pad's) is only a candidate hole: a shadow on the object looks the
//   same. `mask` keeps it filled; the modelling confirms a candidate with other evidence (the laser
//   seeing the table through it, engine/laser/hole_evidence.hpp) before carving it.
// `paper_fill` restores the paper's fill of the outer contour, with no refinement and no holes.
#pragma once

#include <string>

#include <opencv2/core.hpp>

#include "engine/core/capture.hpp"
#include "engine/silhouette/background_colour.hpp"
#include "engine/silhouette/edges.hpp"

namespace beamgrasp {

// Which background the views are segmented against. Automatic: the paper's black pad (edges, fill,
// the mid-level boundary) where the image's border is mostly dark (or the image is grey: it has
// no colours to learn) and that path's silhouette leaves most of the image to the pad; otherwise
// the learnt background colours (engine/silhouette/background_colour.hpp).
enum class Background { Automatic, DarkPad, Colour };

struct SilhouetteSettings {
  Background background = Background::Automatic;
  ColourBackgroundSettings colour;
  double dark_border_level = 64.0;  // grey: a border pixel at or under this is the pad's (a black pad under uneven light)
  double max_pad_share = 0.6;       // the pad path's silhouette over this share of the image: not a pad
  EdgeSettings edges;
  double background_tolerance = 12.0;  // grey levels: an inner region this close to the pad is a candidate hole
  double min_region_area = 40.0;       // px: smaller outer contours (and candidate holes) are noise
  bool paper_fill = false;             // fill every outer contour (the paper)
  int band_px = 5;                     // refine the boundary within this distance inside the edge fill
  int pad_window = 21;                 // px: the window the local pad level is averaged over
  double min_contrast = 14.0;          // grey levels: object minus pad, at the least (the floor c)
  int close_px = 4;                    // px: channels narrower than twice this are closed
  // px added all round after the boundary is placed (0: none). A rig whose views are registered
  // only to its calibration's accuracy sets it: views misregistered by a pixel or two carve each
  // other's rims, and a hull must contain the object.
  int margin_px = 0;
  // Estimate Silhouette::coverage. Only the contour carve reads it; the model pipeline turns it off
  // for the lattice carve (a float image and a pass over the band per view, for nothing).
  bool coverage = true;
};

struct Silhouette {
  cv::Mat mask;                  // 8-bit, 255 object: candidate holes filled, confirmed holes cleared
  cv::Mat hole_candidates;       // 8-bit, 255 where an enclosed region looks like the pad; empty when none
  bool touches_border = false;   // the object may be cut off by the image edge
  int holes_kept = 0;            // holes cleared from mask (confirmed candidates)
  int hole_candidate_count = 0;  // enclosed pad-like regions found
  bool from_capture = false;     // a ready-made mask from the capture was used
  bool by_colour = false;        // segmented against learnt background colours, not the black pad
  BackgroundModel background;    // those colours (empty on the pad path)
  // CV_32F: the object's share of each pixel on either side of the refined boundary, as the
  // grey levels give it ((grey - pad) / (object - pad), clamped to [0, 1]); -1 elsewhere and where
  // the contrast is too low to tell (with margin_px > 0: every pixel's, grown with the mask). Empty
  // without a sub-pixel estimate (a ready-made mask, the paper's fill). subpixel_boundary
  // (engine/silhouette/silhouette_boundary.hpp) places the boundary between pixel centres by it.
  cv::Mat coverage;
};

// Segments one view image. Throws PipelineError naming `view_name` when no object is found.
// `proven_empty` (8-bit, optional): pixels other views prove empty (the carve of the others,
// reprojected); given, the view is segmented against background colours learnt there too.
Silhouette extract_silhouette(const cv::Mat& image, const SilhouetteSettings& s, const std::string& view_name,
                              const cv::Mat& proven_empty = cv::Mat());

// The sub-pixel step alone: `coarse` (a filled edge region, at or outside the true boundary)
// refined within s.band_px of its boundary to the mid-level crossing. Never grows `coarse`. With
// `coverage`, also the object's share of each pixel beside the refined boundary (Silhouette::coverage).
cv::Mat refine_boundary(const cv::Mat& grey, const cv::Mat& coarse, const SilhouetteSettings& s,
                        cv::Mat* coverage = nullptr);

// One view's silhouette: its ready-made mask when the capture has one, else segmented from its
// image. Throws PipelineError naming views[index] when it is empty or the image is missing.
Silhouette extract_silhouette(const View& view, size_t index, const SilhouetteSettings& s,
                              const cv::Mat& proven_empty = cv::Mat());

// Every view of the capture (extract_silhouette of each, the views on every core; a failure names the
// first bad view by index).
std::vector<Silhouette> extract_silhouettes(const Capture& capture, const SilhouetteSettings& s);

// Signed mean distance (px) of `mask`'s boundary outside `truth`'s: (area - true area) / true
// boundary length. 0 for the same mask, +1 for a mask one pixel fatter all round.
double boundary_offset_px(const cv::Mat& mask, const cv::Mat& truth);

}  // namespace beamgrasp
