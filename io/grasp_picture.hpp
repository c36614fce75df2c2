// grasp.png (`beamgrasp plan --render`): the first view with the surface's patches coloured, the
// chosen pair bright and the open jaws drawn at the grasp, like the paper's Figs. 7 and 10.
#pragma once

#include <filesystem>

#include <opencv2/core.hpp>

#include "engine/core/capture.hpp"
#include "engine/grasp/grasp.hpp"

namespace beamgrasp::io {

// The picture (8-bit BGR, the first view's size). The capture must have a view.
cv::Mat grasp_picture(const Capture& capture, const PlanResult& plan, const Gripper& gripper);
// Writes it as PNG, atomically.
void write_grasp_picture(const std::filesystem::path& file, const Capture& capture, const PlanResult& plan,
                         const Gripper& gripper);

}  // namespace beamgrasp::io
