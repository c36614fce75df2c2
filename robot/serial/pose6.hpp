// The controller's pose notation: x, y, z (mm) and fixed-axis angles rx, ry, rz (degrees), the
// rotation being Rz(rz) Ry(ry) Rx(rx), as RAPL-3 writes a location.
#pragma once

#include <array>

#include "engine/core/pose.hpp"

namespace beamgrasp::robot {

using Pose6 = std::array<double, 6>;

Pose6 pose6_of(const Pose& p);
Pose pose_of(const Pose6& p);

}  // namespace beamgrasp::robot
