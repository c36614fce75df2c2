// Image and mesh files as untrusted input, through the same paths the program takes: the header
// checks and limits, decoding, then the pipeline's first stage (the silhouette of a decoded view;
// the bounding box and volume of a mesh). The first byte picks the path (and the mesh format by its
// file name); only InputError and PipelineError may come out.
#include <opencv2/imgcodecs.hpp>

#include "base/error.hpp"
#include "engine/core/mesh.hpp"
#include "engine/silhouette/silhouette.hpp"
#include "fuzz/fuzz_common.hpp"
#include "io/image_file.hpp"
#include "io/mesh_io.hpp"

using namespace beamgrasp;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, size_t size) {
  if (size < 1) return 0;
  static const char* names[] = {"in.png", "in.png", "in.png", "in.pgm", "in.ply", "in.stl", "in.obj", "in.off"};
  const std::string name = names[data[0] & 7];
  const auto file = fuzz::write_file(name, data + 1, size - 1);
  try {
    if ((data[0] & 7) < 4) {
      const cv::Mat img = io::read_image_file(file, cv::IMREAD_GRAYSCALE, "fuzz");
      if (img.cols >= 8 && img.rows >= 8) {
        const Silhouette s = extract_silhouette(img, SilhouetteSettings{}, "fuzz");
        (void)s;
      }
    } else {
      const TriangleMesh m = io::read_mesh(file);
      (void)mesh_volume(m);
    }
  } catch (const InputError&) {
  } catch (const PipelineError&) {
  }
  return 0;
}
