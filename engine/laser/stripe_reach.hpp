// How high the laser can see. The camera watches the stripe from beside the light plane, so the
// higher a lit point stands, the further up the image its stripe runs, and above some height it
// leaves the frame: the sweep says nothing about anything taller. How high that is on the drawn
// rig and on the simulated rig as built, and the scene it broke, are in docs/scenes.md.
#pragma once

#include <optional>

#include "engine/core/capture.hpp"

namespace beamgrasp {

// The highest world point of the light plane (plane_in_camera) that the camera at
// camera_from_world images inside its frame (its top or bottom row), along the image's first,
// middle and last columns
// (the least of the three: the stripe runs across the image, and where it leaves at the top may
// differ from column to column). nullopt when the plane meets none of those columns in front of
// the camera.
std::optional<double> stripe_visible_height(const CameraModel& camera, const Pose& camera_from_world,
                                            const Eigen::Vector4d& plane_in_camera);

// The same over every frame of a sweep: the least of the frames' heights (what the whole sweep
// could see), or nullopt when it has no frame that sees the plane.
std::optional<double> sweep_visible_height(const CameraModel& camera, const Laser& laser);

}  // namespace beamgrasp
