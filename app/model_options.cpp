#include "app/model_options.hpp"

#include <sstream>


namespace beamgrasp::app {

void add_model_options(CLI::App& sub, ModelOptions& o, ModelOptionsFor kind) {
  const bool run = kind == ModelOptionsFor::Run;
  if (run) o.register_views = "auto";
  sub.add_option("--beam-size", o.beam_size, "Beam side, mm")->check(CLI::Range(0.25, 20.0));
  sub.add_flag("--paper", o.paper,
               "The paper's method: one interval per beam, outer-contour fill, facets grouped globally, the jaw "
               "tip on the closing line (and always the lattice carve)");
  sub.add_option("--carve", o.carve,
                 "How the views carve: contour (default: the beams crossed with the silhouette's boundary, "
                 "placed between pixel centres where the grey levels put it) or lattice (the beams' points tested "
                 "against the mask, ends bisected, as the paper did; --paper always carves so)")
      ->check(CLI::IsMember({"lattice", "contour"}));
  sub.add_option("--surface", o.surface,
                 "Where the mesh's vertices between beam rows go: ends (from the beams' interval ends; a top "
                 "between two rows put half way, rims bevelled), silhouettes (on the silhouettes the beams were "
                 "carved from, rims cut through their edge; docs/model.md), or auto (default: silhouettes for a "
                 "capture without laser frames, such as a real photograph set, else ends)")
      ->check(CLI::IsMember({"ends", "silhouettes", "auto"}));
  sub.add_option("--register-views", o.register_views,
                 std::string("on: before carving, shift the views' poses so that their silhouettes agree, and carve "
                             "the silhouettes as found, not grown (the output's registration says what was found and "
                             "whether it was kept); off: carve from the poses as given; auto: register only views "
                             "whose silhouettes disagree by 6 px or more as given (3 times a real arm's errors), else "
                             "as off. Default: ") +
                     (run ? "auto" : "off"))
      ->check(CLI::IsMember({"off", "on", "auto"}));
  sub.add_option("--background", o.background,
                 "What the views are segmented against: auto (default: the black pad's edges and fill where the "
                 "image border is mostly dark and the object leaves most of the image to it, else colours), pad (the "
                 "black pad, always), or colour (a few background colours learnt from the image border, shadows "
                 "and folds of the same colour included, the boundary settled by GrabCut; docs/model.md)")
      ->check(CLI::IsMember({"auto", "pad", "colour"}));
  sub.add_option("--segmentation-rounds", o.colour_rounds,
                 "Rounds of multi-view segmentation for the views segmented by colour: the model reprojected proves "
                 "what lies outside it empty, and those views are segmented again with that evidence (default 1; "
                 "0: none)")
      ->check(CLI::Range(0, 5));
  sub.add_option("--rim-tolerance", o.rim_tolerance_px,
                 "Pixels the contour carve moves every view's silhouette boundary outward (at most 3): the "
                 "tolerance for views calibrated to a fraction of a pixel, whose cones would otherwise cut into each "
                 "other's rims (default: 1 for a capture without laser frames, such as a real photograph set, "
                 "else 0; the lattice carve ignores it)")
      ->check(CLI::Range(0.0, 3.0));
  if (run)
    sub.add_option("--silhouette-margin", o.silhouette_margin_px,
                   "Pixels the cycle's silhouettes are grown by (default 2; 0 with --register-views on, and for the "
                   "views --register-views auto registers)")
        ->check(CLI::Range(0, 10));
}

void add_view_options(CLI::App& sub, ViewOptions& o) {
  sub.add_option("--views", o.views,
                 "fixed: the paper's plan; auto: after its model, take the next-best views and laser sweeps the arm "
                 "reaches (at most --max-extra-views, 10 s of motion), then model and plan again")
      ->check(CLI::IsMember({"fixed", "auto"}));
  sub.add_option("--max-extra-views", o.max_extra_views, "With --views auto: extra views and sweeps at most")
      ->check(CLI::Range(0, 30));
  sub.add_option("--view-gain", o.view_gain,
                 "With --views auto: what a candidate's expected gain counts: rim (the unobserved surface on its "
                 "rim, the default) or volume (the unobserved volume its lines of sight could carve)")
      ->check(CLI::IsMember({"rim", "volume"}));
  sub.add_option("--observed-weight", o.observed_weight,
                 "With --views auto: the re-plan ranks pairs by area x (1 + W x smaller laser share); default 2")
      ->check(CLI::Range(0.0, 10.0));
}

robot::LookAgain look_again(const ViewOptions& o) {
  robot::LookAgain look;
  look.enabled = o.views == "auto";
  look.max_extra_views = o.max_extra_views;
  look.gain = o.view_gain == "volume" ? NextViewGain::Volume : NextViewGain::RimFacets;
  look.observed_weight = o.observed_weight;
  return look;
}

std::string option_line(const ModelOptions& o, ModelOptionsFor kind) {
  const ModelOptions defaults = [kind] {
    ModelOptions d;
    if (kind == ModelOptionsFor::Run) d.register_views = "auto";
    return d;
  }();
  std::ostringstream line;
  line << " --beam-size " << o.beam_size;  // always: the figures depend on it most
  if (o.silhouette_margin_px >= 0) line << " --silhouette-margin " << o.silhouette_margin_px;
  if (o.paper) line << " --paper";
  if (o.carve != defaults.carve) line << " --carve " << o.carve;
  if (o.surface != defaults.surface) line << " --surface " << o.surface;
  if (o.register_views != defaults.register_views) line << " --register-views " << o.register_views;
  if (o.rim_tolerance_px >= 0) line << " --rim-tolerance " << o.rim_tolerance_px;
  return line.str();
}

std::string option_line(const ViewOptions& o) {
  const ViewOptions d;
  if (o.views == d.views) return "";
  std::ostringstream line;
  line << " --views " << o.views;
  if (o.max_extra_views != d.max_extra_views) line << " --max-extra-views " << o.max_extra_views;
  if (o.observed_weight != d.observed_weight) line << " --observed-weight " << o.observed_weight;
  if (o.view_gain != d.view_gain) line << " --view-gain " << o.view_gain;
  return line.str();
}

}  // namespace beamgrasp::app
