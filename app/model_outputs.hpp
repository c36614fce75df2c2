// What `model` and `plan` both write: model.ply, surface_points.ply, model.json (with --eval).
#pragma once

#include <filesystem>
#include <string>

#include <nlohmann/json.hpp>

#include "engine/capture.hpp"
#include "engine/mesh.hpp"
#include "engine/model_pipeline.hpp"

namespace beamgrasp::app {

// The capture's true mesh placed in the world; throws InputError when the capture has no truth.
TriangleMesh load_truth(const std::string& capture_dir, const Capture& capture);

// Writes the three model files under `out` (each atomically) and returns model.json's content.
nlohmann::json write_model_outputs(const std::filesystem::path& out, const std::string& capture_dir,
                                   const Capture& capture, const ModelResult& r, bool paper, bool eval);

}  // namespace beamgrasp::app
