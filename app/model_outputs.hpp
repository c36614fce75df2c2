// What `model` and `plan` both write: model.ply, surface_points.ply, model.json (with --eval).
#pragma once

#include <filesystem>
#include <string>

#include <nlohmann/json.hpp>

#include "engine/core/capture.hpp"
#include "engine/core/mesh.hpp"
#include "engine/model/model_pipeline.hpp"

namespace beamgrasp::app {

// Reads the capture and builds its model as a rig would feed it: views first, then the laser
// frames decoded one at a time and released (so they are never all held at once).
ModelResult stream_model_from_folder(const std::string& capture_dir, Capture& capture, const ModelSettings& s);

// The capture's true mesh placed in the world; throws InputError when the capture has no truth.
TriangleMesh load_truth(const std::string& capture_dir, const Capture& capture);

// Writes the three model files under `out` (each atomically) and returns model.json's content.
nlohmann::json write_model_outputs(const std::filesystem::path& out, const std::string& capture_dir,
                                   const Capture& capture, const ModelResult& r, bool paper, bool eval);

}  // namespace beamgrasp::app
