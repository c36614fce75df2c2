#include "io/grasp_picture.hpp"

#include <algorithm>
#include <cmath>

#include <opencv2/imgproc.hpp>

#include "io/image_file.hpp"

namespace beamgrasp::io {

cv::Mat grasp_picture(const Capture& capture, const PlanResult& plan, const Gripper& gripper) {
  const View& view = capture.views.front();
  const CameraModel& cam = capture.camera_of(view);
  cv::Mat img;
  if (view.image.channels() == 1) cv::cvtColor(view.image, img, cv::COLOR_GRAY2BGR);
  else img = view.image.clone();
  cv::Mat overlay = img.clone();
  const Grasp* best = plan.grasps.empty() ? nullptr : &plan.grasps.front();
  // Far facets first, so the near ones paint over them.
  std::vector<std::pair<double, int>> order;
  const Eigen::Vector3d eye = camera_centre(view.camera_from_world);
  for (size_t f = 0; f < plan.surface.triangles.size(); ++f)
    order.emplace_back(-(plan.surface.vertices[plan.surface.triangles[f][0]] - eye).norm(), int(f));
  std::sort(order.begin(), order.end());
  // The two patches the best grasp rests on in colour (yellow and cyan), every other facet grey,
  // shaded by how squarely it faces the camera so the model's shape still reads.
  const int chosen_a = best ? best->contacts[0].patch : -1, chosen_b = best ? best->contacts[1].patch : -1;
  for (const auto& [d, f] : order) {
    const int label = plan.labels[size_t(f)];
    const auto& t = plan.surface.triangles[size_t(f)];
    const Eigen::Vector3d& p0 = plan.surface.vertices[t[0]];
    const Eigen::Vector3d n = (plan.surface.vertices[t[1]] - p0).cross(plan.surface.vertices[t[2]] - p0).normalized();
    const double facing = std::abs(n.dot((eye - p0).normalized()));
    cv::Scalar colour = cv::Scalar::all(70 + 130 * facing);
    if (label >= 0 && label == chosen_a) colour = {0, 230, 255};
    else if (label >= 0 && label == chosen_b) colour = {255, 230, 0};
    std::vector<cv::Point> pts;
    for (int k = 0; k < 3; ++k) {
      const auto uv = project(cam, view.camera_from_world, plan.surface.vertices[t[k]]);
      if (!uv) break;
      pts.emplace_back(int(std::lround(uv->x())), int(std::lround(uv->y())));
    }
    if (pts.size() == 3) cv::fillConvexPoly(overlay, pts, colour);
  }
  cv::addWeighted(overlay, 0.6, img, 0.4, 0, img);
  if (best) {
    for (const Box& b : finger_boxes(gripper, gripper.max_opening)) {
      cv::Point c[8];
      bool ok = true;
      for (int k = 0; k < 8; ++k) {
        const auto uv = project(cam, view.camera_from_world, transform_point(best->world_from_tool, corner(b, k)));
        if (!uv) ok = false;
        else c[k] = cv::Point(int(std::lround(uv->x())), int(std::lround(uv->y())));
      }
      if (!ok) continue;
      for (int a = 0; a < 8; ++a)
        for (int bit : {1, 2, 4})
          if (!(a & bit)) cv::line(img, c[a], c[a | bit], cv::Scalar(0, 0, 255), 1, cv::LINE_AA);
    }
    for (const Contact& ct : best->contacts)
      if (const auto uv = project(cam, view.camera_from_world, ct.point))
        cv::circle(img, cv::Point(int(uv->x()), int(uv->y())), 3, cv::Scalar(255, 0, 255), -1);
  }
  const char* legend = best ? "yellow, cyan: the patches the jaws close on; red: the open jaws; magenta: contacts"
                             : "no grasp found";
  cv::putText(img, legend, {8, img.rows - 10}, cv::FONT_HERSHEY_SIMPLEX, 0.4, cv::Scalar(255, 255, 255), 1, cv::LINE_AA);
  return img;
}

void write_grasp_picture(const std::filesystem::path& file, const Capture& capture, const PlanResult& plan,
                         const Gripper& gripper) {
  write_png_file(file, grasp_picture(capture, plan, gripper));
}


}  // namespace beamgrasp::io
