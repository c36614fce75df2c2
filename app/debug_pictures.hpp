// `model --debug DIR`: pictures to see what the segmentation and the laser found.
//  - views/NN.png: each view with its silhouette's boundary (green), the candidate holes that were
//    not confirmed (yellow), the confirmed, carved holes (red), and the model reprojected (blue);
//  - background/NN.png: for each view segmented by colour, the pixels its background colours
//    explain (tinted magenta) and the colours as swatches along the top, each as wide as its share;
//  - rounds/K_NN.png: what round K of the multi-view segmentation did to view NN: proven empty
//    (shaded blue), the silhouette before (grey) and after (green), pixels removed (red), added (yellow);
//  - laser/NNN.png: each laser frame with its triangulated points drawn over it (object cyan,
//    table magenta).
// The folder is written under a temporary name and renamed when complete.
#pragma once

#include <filesystem>

#include "robot/runs/scene_run.hpp"
#include <string>

#include "engine/core/capture.hpp"
#include "engine/model/model_pipeline.hpp"

namespace beamgrasp::app {

void write_debug_pictures(const std::filesystem::path& dir, const std::string& capture_dir, const Capture& capture,
                          const ModelResult& r, const ModelSettings& settings);

// run --objects --debug DIR: for each attempt and view, the view darkened with each object the
// scene model was separated into outlined in its own colour (thick: confirmed by the laser; thin:
// ambiguous or phantom) and numbered as run.json lists them: DIR/AA-VV.png, and DIR/pictures.txt saying so.
void write_scene_pictures(const std::filesystem::path& dir, const sim::SceneRunOutcome& outcome);

}  // namespace beamgrasp::app
