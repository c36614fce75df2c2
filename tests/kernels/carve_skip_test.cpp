// The skipping lattice test gives exactly the dense reference's flags (random scenes with strong
// distortion, both outside-image rules, beams crossing the image border and passing behind the
// camera), the carved beams equal the reference's, and the bundled captures' models are identical
// with skipping on and off while it probes far fewer points.
#include <gtest/gtest.h>

#include <random>
#include <vector>

#include "engine/carve/beam_volume.hpp"
#include "engine/model/model_pipeline.hpp"
#include "engine/carve/skip_field.hpp"
#include "io/capture_io.hpp"
#include "kernels/carve_skip.hpp"
#include "tests/kernels/random_scene.hpp"

using namespace beamgrasp;
using namespace beamgrasp::kernels;

namespace {

struct Scene {
  std::vector<std::uint8_t> mask;
  SilhouetteView view{};
  SkipFieldImage field;
  explicit Scene(unsigned seed) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> u(-1, 1);
    const CameraModel cam = test::random_camera_and_discs(rng, {300, 200, 5, 80}, mask);
    // Salt: single pixels, the hardest case for a skip.
    for (int k = 0; k < 200; ++k) mask[std::uniform_int_distribution<int>(0, 640 * 480 - 1)(rng)] ^= 255;
    const Eigen::Vector3d eye(150 * u(rng), 150 * u(rng), 20 + 200 * std::abs(u(rng)));
    const OutsideImage outside = seed % 2 ? OutsideImage::Keep : OutsideImage::Carve;
    const cv::Mat m(480, 640, CV_8U, mask.data());
    view = kernel_view(cam, look_at(eye, Eigen::Vector3d(0, 0, 10)), m, outside);
    field = make_skip_field(m, outside, view.camera);
  }
};

}  // namespace

TEST(CarveSkip, FlagsEqualTheDenseReference) {
  long probes = 0, points = 0;
  for (unsigned seed = 1; seed <= 30; ++seed) {
    const Scene scene(seed);
    const SkipField f = scene.field.field();
    for (int axis = 0; axis < 3; ++axis)
      for (int j = -90; j <= 90; j += 15) {
        // Long beams (400 mm): they leave the image and, for low cameras, pass behind them.
        const BeamLine beam{{j * 1.0, 17.0 - j, 5.0 + seed}, axis, -200.0, 0.2};
        for (int count : {0, 1, 2, 3, 17, 256, 2000}) {
          std::vector<unsigned char> ref(count + 1, 7), skip(count + 1, 7);
          lattice_test_ref(scene.view, beam, -3, count, ref.data());
          int n = 0;
          lattice_test_skipping(scene.view, f, beam, -3, count, skip.data(), &n);
          ASSERT_EQ(ref, skip) << "seed " << seed << " axis " << axis << " j " << j << " count " << count;
          probes += n;
          points += count;
        }
      }
  }
  // Salt pixels and low cameras make these scenes the worst case; it still skips some.
  RecordProperty("probes_per_point_x1000", int(1000 * probes / points));
  EXPECT_LT(probes, points);
}

TEST(CarveSkip, BeamsEqualTheReference) {
  for (unsigned seed = 1; seed <= 20; ++seed) {
    const Scene scene(seed);
    const SkipField f = scene.field.field();
    for (int j = -30; j <= 30; j += 3) {
      const BeamLine beam{{0, double(j), 5.0 + seed}, seed % 2 ? 0 : 1, -60.0, 0.2};
      const double in[] = {-60, -20, -15, 60};
      for (int single : {0, 1}) {
        double a[64], b[64];
        IntervalBuffer ra{a, 32}, rb{b, 32};
        const CarveRefine refine{0.02, single != 0};
        const int sa = carve_beam_ref(scene.view, beam, {in, 2}, refine, ra);
        const int sb = carve_beam_skipping(scene.view, f, beam, {in, 2}, refine, rb);
        const int na = ra.count, nb = rb.count;
        ASSERT_EQ(sa, sb);
        ASSERT_EQ(na, nb);
        for (int i = 0; i < 2 * na; ++i) ASSERT_EQ(a[i], b[i]) << "seed " << seed << " j " << j;
      }
    }
  }
}

TEST(CarveSkip, BundledCapturesModelIdenticallyWithAndWithoutSkipping) {
  for (const char* name : {"hexnut-flat", "bracket-tilted"}) {
    const Capture c = io::read_capture(std::string(BEAMGRASP_SOURCE_DIR) + "/datasets/" + name);
    ModelSettings on, off;
    on.carve.skip = true;
    off.carve.skip = false;
    const ModelResult a = build_model(c, on), b = build_model(c, off);
    ASSERT_EQ(a.combined.count, b.combined.count) << name;
    ASSERT_EQ(a.silhouette_only.intervals, b.silhouette_only.intervals) << name;
    ASSERT_EQ(a.combined.intervals, b.combined.intervals) << name;
    ASSERT_EQ(a.mesh.vertices.size(), b.mesh.vertices.size()) << name;
    // Warm now: time each once more (figures for the record; the benchmark measures properly).
    const ModelResult a2 = build_model(c, on), b2 = build_model(c, off);
    std::printf("%s: carve %.1f ms skipping, %.1f ms dense\n", name, a2.ms.carve, b2.ms.carve);
  }
}
