// II.E by the silhouette's boundary (kernels/contour_carve.hpp): each view's boundary segments,
// undistorted once into normalised coordinates and binned by their angle around each stack's
// axis, then every beam crossed with the few segments of its bin.
#pragma once

#include <vector>

#include "engine/carve/beam_volume.hpp"
#include "engine/core/camera.hpp"
#include "engine/silhouette/silhouette_boundary.hpp"
#include "kernels/contour_carve.hpp"

namespace beamgrasp {

// One view's boundary as the beams see it: the segments in normalised coordinates, and per stack
// (x, y) the bins of their pencil angles. Owns the arrays the kernel's ContourPencil points at.
class ViewContour {
 public:
  // `aim`: a world point the beams surround (the workspace centre): the pencil's angles are measured
  // from its direction, so that the beams' angles never wrap.
  // `k`: whose undistortion (every kernel set gives identical segments).
  ViewContour(const CameraModel& cam, const Pose& camera_from_world, const BoundarySegments& boundary,
              const Eigen::Vector3d& aim, int bins_per_stack, double min_depth,
              const kernels::KernelSet& k = kernels::active_kernels());
  ViewContour(const ViewContour&) = delete;  // the pencils point into this object's arrays
  ViewContour& operator=(const ViewContour&) = delete;
  ViewContour(ViewContour&&) = default;      // a vector's move keeps its buffer, so the pointers hold
  const kernels::ContourPencil& pencil(int axis) const { return pencil_[axis]; }
  size_t segments() const { return x0_.size(); }
  // The longest run (px) whose chord, after undistortion, stays within chord_tolerance_px of the
  // true image of the straight pixel side anywhere in the image (estimated at the image corners,
  // where the lens bends most). pixel_boundary is asked for runs no longer than this.
  static int longest_straight_run(const CameraModel& cam, double chord_tolerance_px = 0.005);

 private:
  struct Bins {
    std::vector<int> first, segment, always;
  };
  void bin_stack(int axis, const Eigen::Vector3d& aim_camera, int bins, const kernels::KernelSet& k);
  std::vector<double> x0_, y0_, x1_, y1_;
  Bins bins_[2];
  kernels::ContourPencil pencil_[2];
};

// The boundary of `mask` as the contour carve needs it, undistorted and binned: placed between
// pixel centres by `coverage` (Silhouette::coverage) when given (subpixel_boundary), else the sides
// of the mask's pixels (pixel_boundary, with runs short enough for the lens); moved `outward_px`
// outward as view_boundary says.
ViewContour view_contour(const CameraModel& cam, const Pose& camera_from_world, const cv::Mat& mask,
                         OutsideImage outside, const BeamModel& m, double min_depth, const cv::Mat& coverage = {},
                         const kernels::KernelSet& k = kernels::active_kernels(), double outward_px = 0.0);

// The boundary view_contour carves by: subpixel_boundary where `coverage` is given or the boundary
// is moved `outward_px` out, else pixel_boundary with runs short enough for the lens. It does not
// depend on the view's pose.
BoundarySegments view_boundary(const CameraModel& cam, const cv::Mat& mask, OutsideImage outside,
                               const cv::Mat& coverage = {}, double outward_px = 0.0);

// A boundary moved further out than half a pixel, which a crossing between two centres cannot
// reach: the mask grown by whole pixels (a disc), and what is left for the crossings, under half a
// pixel either way. The carve (view_boundary) and the mesh's silhouette vertices both take it, so
// that the surface stands where the carve stopped.
struct GrownRim {
  int grown_px = 0;           // the disc's radius; 0: the mask as it is
  double remainder_px = 0.0;  // outward_px - grown_px
};
GrownRim grown_rim(double outward_px);
cv::Mat grow_mask(const cv::Mat& mask, int grown_px);  // the mask itself where grown_px is 0

// view_contour from a boundary already extracted (one boundary, carved from several poses).
ViewContour view_contour(const CameraModel& cam, const Pose& camera_from_world, const BoundarySegments& boundary,
                         const BeamModel& m, double min_depth, const kernels::KernelSet& k = kernels::active_kernels());

// Carves every beam against one view's boundary (threads over beams; the result does not depend on
// them).
void carve_view_contour(const BeamModel& m, const ViewContour& view, const CarveSettings& s, BeamData& d);

}  // namespace beamgrasp
