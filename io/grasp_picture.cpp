#include "io/grasp_picture.hpp"

#include <algorithm>
#include <cmath>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "io/json_fields.hpp"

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
  for (const auto& [d, f] : order) {
    const int label = plan.labels[f];
    cv::Scalar colour((label * 67) % 200 + 30, (label * 131) % 200 + 30, (label * 197) % 200 + 30);
    if (best && (label == best->contacts[0].patch || label == best->contacts[1].patch)) colour = {0, 255, 255};
    std::vector<cv::Point> pts;
    for (int k = 0; k < 3; ++k) {
      const auto uv = project(cam, view.camera_from_world, plan.surface.vertices[plan.surface.triangles[f][k]]);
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
  return img;
}

void write_grasp_picture(const std::filesystem::path& file, const Capture& capture, const PlanResult& plan,
                         const Gripper& gripper) {
  std::vector<uchar> png;
  cv::imencode(".png", grasp_picture(capture, plan, gripper), png);
  write_text_atomically(file.string(), std::string(png.begin(), png.end()));
}


}  // namespace beamgrasp::io
