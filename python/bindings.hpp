// What the Python module's files share: images between OpenCV and NumPy, and where each file's part
// of the module is defined (module.cpp: the engine; sim_module.cpp: the simulated workcell).
#pragma once

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <opencv2/core.hpp>

namespace beamgrasp::python {

namespace py = pybind11;

// An 8-bit image (H x W gray, or H x W x 3 BGR) over a NumPy array's memory, valid while `array`
// lives (a C-contiguous uint8 array is not copied); throws InputError naming `what` for any other
// shape or type.
struct ArrayImage {
  py::array_t<std::uint8_t> array;
  cv::Mat image;
};
ArrayImage image_over_array(const py::array& a, const std::string& what);
// The same, copied.
cv::Mat image_from_array(const py::array& a, const std::string& what);
// The image as a NumPy array (copied): H x W, or H x W x C.
py::array_t<std::uint8_t> array_from_image(const cv::Mat& img);

void define_engine(py::module_& m);
void define_sim(py::module_& sim);

}  // namespace beamgrasp::python
