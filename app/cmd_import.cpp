// `beamgrasp import FORMAT SOURCE --out CAPTURE`: a public multi-view set into a capture folder.
#include <cstdio>

#include "app/commands.hpp"
#include "base/error.hpp"
#include "io/output_folder.hpp"
#include "io/colmap_import.hpp"
#include "io/multiview_import.hpp"
#include "io/nerf_import.hpp"

namespace beamgrasp::app {

namespace {
struct ImportOptions {
  std::string format, source, out, images, masks, up, outside = "keep";  // up "": the format's default
  std::vector<std::string> leave_out, only;
  std::vector<double> box;
  double scale = 0;  // 0: the format's default (Middlebury: metres to mm)
  bool all_views = false;
};
}  // namespace

std::function<ExitStatus()> add_import_command(CLI::App& app) {
  auto opt = std::make_shared<ImportOptions>();
  CLI::App* sub = app.add_subcommand(
      "import", "Write a capture from a multi-view set (Middlebury, projection matrices, COLMAP, NeRF transforms.json)");
  sub->add_option("format", opt->format,
                  "middlebury (a folder with *_par.txt), pmatrix (a list of 3x4 P matrices), colmap (a text model: "
                  "cameras.txt and images.txt) or nerf (a transforms.json, instant-ngp or nerfstudio)")
      ->required()
      ->check(CLI::IsMember({"middlebury", "pmatrix", "colmap", "nerf"}));
  sub->add_option("source", opt->source,
                  "middlebury: the folder (or its *_par.txt); pmatrix: a file of lines 'image p11 ... p34' (after an "
                  "optional count line), or a folder of NAME.P / NAME.txt files beside the images; colmap: the model "
                  "folder (e.g. sparse/0); nerf: the transforms.json or its folder")
      ->required();
  sub->add_option("--out", opt->out, "Capture folder to write (replaced only when complete)")->required();
  sub->add_option("--images", opt->images,
                  "pmatrix: the folder holding the images (default: beside the matrices); colmap: the folder the "
                  "image names are relative to (default: the first of MODEL/images, MODEL/../images, "
                  "MODEL/../../images, MODEL that has them)");
  sub->add_option("--masks", opt->masks, "Folder of ready-made masks, matched to the images by file stem");
  sub->add_option("--leave-out", opt->leave_out,
                  "A view (image name or stem) kept out of the views and written with its camera under truth/");
  sub->add_option("--only", opt->only, "Take only these views (names or stems)");
  sub->add_flag("--all-views", opt->all_views, "middlebury: take every view, not only *_good_silhouette_images.txt");
  sub->add_option("--scale", opt->scale,
                  "Source units to mm (default: middlebury 1000; pmatrix, colmap and nerf have no unit: the scale "
                  "that makes the workspace's longest side 120 mm)")
      ->check(CLI::PositiveNumber);
  sub->add_option("--up", opt->up,
                  "The source axis that points up in the capture: x, y, z, -x, -y, -z, or auto (the cameras' mean "
                  "image-up, or the normal of their ring where they stand on one). Default: z; auto for colmap "
                  "and nerf")
      ->check(CLI::IsMember({"x", "y", "z", "-x", "-y", "-z", "auto"}));
  sub->add_option("--box", opt->box, "Workspace, mm in the capture frame: xmin ymin zmin xmax ymax zmax "
                                     "(default: the box of the object's coarse hull from its silhouettes, or what the views see where none shows an object)")
      ->expected(6);
  sub->add_option("--outside", opt->outside, "outside_image: keep (the object may leave the frame) or carve")
      ->check(CLI::IsMember({"keep", "carve"}));
  return [opt]() {
    // Before decoding the source, which it must not replace or hold.
    io::OutputFolder::check_target(opt->out, {"capture.json"}, {opt->source, opt->images, opt->masks});
    std::vector<io::SourceView> views;
    io::ImportSettings s;
    if (opt->format == "middlebury") {
      views = io::read_middlebury(opt->source);
      s.scale = 1000.0;
      if (!opt->all_views) {
        s.only = io::middlebury_good_views(opt->source);
        s.only_from = io::middlebury_good_views_file(opt->source).string();
      }
    } else if (opt->format == "colmap") {
      views = io::read_colmap(opt->source, opt->images);
      s.auto_scale = true;
      s.up = "auto";
    } else if (opt->format == "nerf") {
      views = io::read_nerf(opt->source);
      s.auto_scale = true;
      s.up = "auto";
    } else {
      views = io::read_projection_matrices(opt->source, opt->images);
      s.auto_scale = true;  // a projective P has no unit
    }
    if (opt->scale > 0) {
      s.scale = opt->scale;
      s.auto_scale = false;
    }
    if (!opt->only.empty()) s.only = opt->only;
    if (!opt->up.empty()) s.up = opt->up;
    s.outside = opt->outside == "keep" ? OutsideImage::Keep : OutsideImage::Carve;
    s.masks = opt->masks;
    s.leave_out = opt->leave_out;
    if (!opt->box.empty()) {
      Workspace w{{opt->box[0], opt->box[1], opt->box[2]}, {opt->box[3], opt->box[4], opt->box[5]}};
      if (!(w.min.array() < w.max.array()).all()) throw InputError("--box", "each min must be below its max");
      s.box = w;
    }
    const io::ImportReport r = io::import_multiview(views, s, opt->out);
    char chosen[64];
    std::snprintf(chosen, sizeof chosen, " (chosen: the workspace %.0f mm)", io::ImportSettings::kAutoWorkspaceMm);
    std::printf("import: %d views (%d with masks), %d held out under truth/, scale %.6g mm per source unit%s, up "
                "(%.3f %.3f %.3f) of the source%s, workspace [%.1f %.1f %.1f] to [%.1f %.1f %.1f] mm%s -> %s\n",
                r.views, r.masks, r.held_out, r.scale, s.auto_scale && !s.box ? chosen : "",
                r.up_in_source.x(), r.up_in_source.y(), r.up_in_source.z(), s.up == "auto" ? " (from the cameras)" : "",
                r.workspace.min.x(), r.workspace.min.y(), r.workspace.min.z(), r.workspace.max.x(),
                r.workspace.max.y(), r.workspace.max.z(), s.box ? "" : (" (" + r.workspace_from + ")").c_str(),
                opt->out.c_str());
    if (r.deskewed > 0)
      std::printf("import: %d views had a skewed camera (K[1] != 0), which captures do not carry: their images "
                  "were resampled along their rows to a camera without skew\n",
                  r.deskewed);
    if (r.mirrored)
      std::printf("import: the source's world is mirrored (as given, the scene lies behind the cameras): its z "
                  "was flipped, so the capture is the mirror image of the scene\n");
    return ExitStatus::Ok;
  };
}

}  // namespace beamgrasp::app
