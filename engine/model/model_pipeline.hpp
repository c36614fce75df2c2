// Sections II.D-II.G as one list of stage calls: silhouettes, carve, laser, combine, mesh.
#pragma once

#include <atomic>
#include <functional>

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "engine/carve/beam_volume.hpp"
#include "engine/laser/combine.hpp"
#include "engine/carve/view_contour.hpp"
#include "engine/laser/laser.hpp"
#include "engine/laser/laser_carve.hpp"
#include "engine/core/mesh.hpp"
#include "engine/laser/hole_evidence.hpp"
#include "engine/silhouette/silhouette.hpp"
#include "engine/model/view_registration.hpp"

namespace beamgrasp {

struct ModelSettings {
  double beam_size = 2.0;       // mm
  bool paper = false;           // the paper's single-interval beams and outer-contour fill
  SilhouetteSettings silhouettes;
  HoleEvidenceSettings holes;    // which candidate holes the laser confirms
  CarveSettings carve;
  LaserExtractSettings laser;
  CombineSettings combine;        // paper mode: the cookie cutter
  LaserCarveSettings laser_carve; // full mode: what the laser proves empty
  // The mesh's vertices on edges along no beam placed on the silhouettes (engine/model/model_mesh.hpp).
  // Off by default: the surface then sits on its silhouettes (within 0.61 px in every bundled
  // view, against 1.47 px), but the mesh and plan take 4.5 and 1.8 times as long (63% more
  // facets), and in the simulated cycle, whose masks are grown by a 2 px margin, the grasps come
  // out wider at a real arm's errors (docs/results.md, "The surface").
  bool silhouette_vertices = false;
  // ... and on by itself for a capture without laser frames, where the silhouettes are all the
  // evidence there is (a real multi-view set; --surface ends turns it off).
  bool silhouette_vertices_without_laser = true;
  // px the contour carve moves every view's boundary outward (subpixel_boundary's outward_px), the
  // mesh's silhouette vertices with it. A hull is the intersection of the views' cones: where the
  // views' calibration disagrees by a fraction of a pixel, each view cuts into the others' rims, and
  // the model stands inside what every view saw, thin parts first. rim_tolerance_px_without_laser
  // applies instead where the capture has no laser frames (a real photograph set, calibrated by
  // another tool); on the rig the simulated arm's error is the silhouettes' margin's to absorb.
  // The lattice carve tests whole pixels and takes neither. A pixel without laser frames, not half:
  // on the real sets half a pixel left the held-out views missing more than a voxel carve does.
  double rim_tolerance_px = 0.0;
  double rim_tolerance_px_without_laser = 1.0;
  // Register the views to each other first (engine/model/view_registration.hpp): off by default (a
  // capture's poses are taken as given); register_views_in below turns it on.
  RegistrationSettings registration;
  // Rounds of multi-view segmentation where views were segmented by background colour: the model
  // reprojected into each such view proves what lies outside it empty, the view is segmented again
  // with that evidence (engine/silhouette/background_colour.hpp), and everything is carved again.
  // A cloth fold or a shadow that only one view takes as object is cleared this way. The pad path's
  // views are left as they are.
  int colour_rounds = 1;
  // px beyond the reprojected model that are not proven empty, on top of 1.5 beams' width in the
  // view (the model's discretisation).
  double proof_margin_px = 2.0;
  // A view whose silhouette lies less than this share within the reprojected model gets no proofs.
  double min_proof_agreement = 0.8;
  // Where a capture has no laser frames, a pad view with a solid region (surviving an opening of
  // this many px) of at least max_pad_excess_share of its silhouette outside the others' carve is
  // segmented again by colour with the proofs (a cloth fold, a stain).
  int pad_excess_open_px = 3;
  double max_pad_excess_share = 0.03;
  // Where a capture has no laser frames, what is left of a pad view's excess (the thin lit edge
  // of a dark cloth, a small fold) loses the pixels closer in grey to the pad than to the object:
  // clear_dark_excess below. Off: the silhouettes as segmented.
  bool clear_dark_excess = true;
};

// One round of the multi-view segmentation, for --debug: each view's silhouette before it, and
// what the round proved empty (empty matrices for views it left alone).
struct SegmentationRound {
  std::vector<cv::Mat> before;        // the mask the round started from
  std::vector<cv::Mat> proven_empty;  // 255: outside the other views' carve
};

// Whether the views are registered to each other before carving: Off (the poses as given, the
// silhouettes grown by their margin), On (registered, and the silhouettes carved as found, not
// grown: the margin was there to absorb the misregistration), or Auto (registered only when the
// views as given disagree by at least kAutoRegistrationPx; otherwise, or when the shifts are
// refused, carved as with Off).
enum class RegisterViews { Off, On, Auto };
// The threshold, measured on the simulated workcell (docs/results.md, "Registration"): at a real
// arm's errors the views disagree by 1.9-5.5 px and registering gains nothing there while its 0 px
// margin breaks faces up; at 3 times those errors by 5.3-9.3 px, where registering holds the small
// parts and halves the width error.
inline constexpr double kAutoRegistrationPx = 6.0;
// Sets `settings` for the mode (its silhouettes' margin as the one used when the shifts are refused).
void register_views_in(ModelSettings& settings, RegisterViews mode);

struct ModelTimings {
  double silhouettes = 0, carve = 0, laser = 0, combine = 0, mesh = 0;  // ms
};

struct ModelResult {
  BeamModel beams;
  BeamData silhouette_only;     // after carving, before the laser (candidate holes filled)
  BeamData combined;
  LaserSurface laser;
  std::vector<Silhouette> silhouettes;
  TriangleMesh mesh;            // closed, world coordinates, mm
  std::vector<Eigen::Vector3d> surface_points;  // beam endpoints on the surface, then laser points
  ModelTimings ms;
  std::vector<std::string> warnings;
  std::optional<ViewRegistration> registration;  // when settings.registration.enabled
  std::vector<SegmentationRound> rounds;         // the multi-view segmentation's rounds, in order
  // The pad views' silhouettes before clear_dark_excess, and what the others proved empty there
  // (empty matrices for views it left alone).
  SegmentationRound dark_excess;
  // Each silhouette's camera and camera_from_world, as carved (after any registration).
  std::vector<std::pair<CameraModel, Pose>> view_poses;
};

// With s.registration.enabled: the views' corrections (register_views) found on `capture`'s
// silhouettes and applied to it (apply_registration); build_model then models the capture as it
// stands. Without: nothing, and nullopt.
std::optional<ViewRegistration> register_capture(Capture& capture, const ModelSettings& s);

// Each view's silhouette as the carving kernels test points against it (the masks are borrowed:
// they must outlive the result).
std::vector<kernels::SilhouetteView> kernel_views(const Capture& capture, const std::vector<Silhouette>& silhouettes);

// The evidence of one round of the multi-view segmentation: for each view segmented by colour,
// the pixels outside `model`'s reprojection, grown by the discretisation and the margin (an empty
// matrix for a view whose silhouette the model does not broadly agree with). Empty when no view
// was segmented by colour.
SegmentationRound proofs_of_emptiness(const Capture& capture, const ModelResult& model, const ModelSettings& s);

// Throws PipelineError for an empty silhouette (naming the view) or a model carved to nothing.
// With settings.registration.enabled, a copy of the capture is registered first (register_capture).
ModelResult build_model(const Capture& capture, const ModelSettings& settings);

// The same pipeline fed as the rig produces its images: each view is segmented and carved when it
// arrives, each laser frame's stripe triangulated when it arrives; finish() combines and meshes.
// Any arrival order gives exactly build_model's result (carving is order independent; the laser
// points are kept per frame and joined in frame order). In full mode each laser frame's proofs of
// empty space (engine/laser/laser_carve.hpp) are tested when it arrives, once every view is in, so that
// finish() is left with the last frame's share, the ends' refinement and the surface.
// One caller at a time: add_view, add_laser_frame and finish share the stream's state unguarded
// (each parallelises its own work inside), so a rig that delivers views and frames on two threads
// queues them to one.
class ModelStream {
 public:
  // `capture` supplies the camera, workspace, outside_image and laser plane; its images are not
  // read here (they arrive through add_view and add_laser_frame). It must outlive the stream.
  ModelStream(const Capture& capture, const ModelSettings& settings);
  // What other views prove empty in view `index` (8-bit, 255 empty), for its segmentation: set
  // before the view arrives (extract_silhouette).
  void prove_empty(size_t index, cv::Mat proven_empty);
  void add_view(size_t index, const View& view);
  void add_laser_frame(size_t index, const View& frame);
  // Every view (laser frame) at once, as indices 0, 1, ...: the silhouettes (stripes) on every
  // core; the same result as adding them one by one.
  void add_views(const std::vector<View>& views);
  void add_laser_frames(const std::vector<View>& frames);
  // Throws PipelineError naming the first view or laser frame of the capture that never arrived.
  // On a stream that is done with (std::move(stream).finish()) the result takes the stream's beam
  // data instead of a copy: one copy of the beams fewer at the peak.
  ModelResult finish() &;
  ModelResult finish() &&;

 private:
  // Carves `data` by view `index` (with its contour when already prepared).
  void carve_by(size_t index, BeamData& data, const ViewContour* ready = nullptr);
  ViewContour contour_of(size_t index) const;
  void check_all_arrived() const;
  ModelResult finish_from(BeamData silhouette_only);
  void carve_confirmed_holes(const LaserSurface& laser, BeamData& data);
  void triangulate(size_t index, const View& frame);
  // Frames just triangulated: linked with their neighbours, then proven once every view is in.
  void frames_arrived(const std::vector<int>& frames);
  void prove_waiting_frames();
  // Labels view `index`'s candidate holes and finds the laser points under them of every frame
  // already here (each frame that comes later finds its own: see triangulate).
  void sight_candidates(size_t index);
  // The laser points of frame `frame` under view `view`'s candidate holes (none without candidates).
  CandidateHits hits_of(size_t view, size_t frame) const;

  const Capture& capture_;
  ModelSettings s_;
  double rim_px_;  // the rim tolerance for this capture (with or without laser frames)
  BeamModel beams_;
  BeamData data_;
  std::vector<Silhouette> silhouettes_;
  std::vector<cv::Mat> proven_empty_;
  std::vector<char> have_view_;
  std::vector<std::pair<CameraModel, Pose>> view_poses_;  // each view's camera, as it arrived
  std::vector<LaserSurface> frame_points_;
  std::atomic<std::int64_t> laser_peaks_{0};  // against kMaxLaserPoints (engine/laser/laser.hpp)
  std::vector<char> have_frame_;
  // Each view's candidate holes, and per view and frame the laser points under them
  // (engine/laser/hole_evidence.hpp): found as views and frames arrive, not after the last frame.
  std::vector<HoleCandidates> hole_candidates_;
  std::vector<std::vector<CandidateHits>> hole_hits_;  // [view][frame]
  // Full mode: what the frames prove empty, found as they arrive (engine/laser/laser_carve.hpp). The
  // proofs need the silhouette model, so they start when the last view is in; frames before that
  // wait. A view or frame that arrives again starts them over.
  LaserEvidence evidence_;
  std::unique_ptr<LaserProofs> proofs_;
  std::vector<int> waiting_frames_;
  std::vector<char> frame_proven_;
  ModelTimings ms_;
};

// Pixels of view `index` the model proves empty: outside its reprojection grown by the model's
// discretisation (`beams` beams at the workspace's centre) and s.proof_margin_px (255 there). Empty
// when the view's silhouette lies less than s.min_proof_agreement within the grown reprojection:
// a model that leaves most of a view out proves nothing about it.
cv::Mat proven_empty_in_view(const Capture& capture, const ModelResult& model, size_t index, const ModelSettings& s,
                             double beams);
// The same from the model's reprojection into the view (reproject_mesh), when it is at hand.
cv::Mat proven_empty_in_view(const Capture& capture, const ModelResult& model, size_t index, const ModelSettings& s,
                             double beams, const cv::Mat& seen);

// A pad view's silhouette can take in what is darker than the object but brighter than the pad's
// black: the lit edge of a dark cloth, a grey fold beside the object. The other views' carve
// proves such a region empty (proven_empty_in_view), and its grey says it is background. So each
// pad view of a capture without laser frames (a real photograph set, where the silhouettes are
// all the evidence) loses the proven-empty pixels closer in grey to the pad (the median outside
// its silhouette) than to the object (the median inside the model's reprojection). The model does
// not change, as no ray through those pixels meets it; the silhouettes do, and with them what a
// held-out comparison, the debug pictures and the surface evidence read. Thin parts the others
// missed are kept: they have the object's grey. Fills model.dark_excess; does nothing with
// s.clear_dark_excess off, with laser frames, or in the paper's mode.
void clear_dark_excess(const Capture& capture, ModelResult& model, const ModelSettings& s);

// The settings of a first (or not last) round: GrabCut off where rounds of multi-view
// segmentation follow (the round with the evidence settles the boundaries).
ModelSettings first_round_settings(const ModelSettings& settings);

// The rounds of multi-view segmentation (ModelSettings::colour_rounds) after a first model `first`
// built with first_round_settings: each round proves pixels empty, and `feed` gives a fresh stream
// (its proofs set) every view and laser frame again. `first` unchanged where no view was segmented
// by colour; the result's `rounds` lists what each round did. Then clear_dark_excess.
ModelResult segment_again_by_colour(const Capture& capture, ModelResult first, const ModelSettings& settings,
                                    const std::function<void(ModelStream&)>& feed);

}  // namespace beamgrasp
