#include "app/model_settings.hpp"

#include "engine/pipeline/plan_capture.hpp"

namespace beamgrasp::app {

RegisterViews register_views_mode(const std::string& name) {
  if (name == "on") return RegisterViews::On;
  if (name == "auto") return RegisterViews::Auto;
  return RegisterViews::Off;  // the caller has checked the name
}

Background background_mode(const std::string& name) {
  if (name == "pad") return Background::DarkPad;
  if (name == "colour") return Background::Colour;
  return Background::Automatic;
}

ModelSettings model_settings(const ModelOptions& o) {
  ModelSettings s;
  PlanSettings unused;
  s.beam_size = o.beam_size;
  if (o.paper) use_paper_method(s, unused);
  s.carve.method = o.carve == "contour" ? CarveMethod::Contour : CarveMethod::Lattice;
  s.silhouette_vertices = o.surface == "silhouettes";
  s.silhouette_vertices_without_laser = o.surface == "auto";
  register_views_in(s, register_views_mode(o.register_views));
  if (o.silhouette_margin_px >= 0) s.silhouettes.margin_px = o.silhouette_margin_px;
  s.silhouettes.background = background_mode(o.background);
  s.colour_rounds = o.colour_rounds;
  if (o.rim_tolerance_px >= 0) s.rim_tolerance_px = s.rim_tolerance_px_without_laser = o.rim_tolerance_px;
  return s;
}

PlanSettings plan_settings(const ModelOptions& o) {
  PlanSettings p;
  ModelSettings unused;
  if (o.paper) use_paper_method(unused, p);
  return p;
}

robot::ModelChoice model_choice(const ModelOptions& o) {
  robot::ModelChoice c;
  c.beam_size = o.beam_size;
  c.carve = o.carve == "contour" ? CarveMethod::Contour : CarveMethod::Lattice;
  c.silhouette_vertices = o.surface == "silhouettes";
  c.paper = o.paper;
  c.register_views = register_views_mode(o.register_views);
  if (o.silhouette_margin_px >= 0) c.silhouette_margin_px = o.silhouette_margin_px;
  if (o.rim_tolerance_px >= 0) c.rim_tolerance_px = o.rim_tolerance_px;
  return c;
}

}  // namespace beamgrasp::app
