// Kernels per variant. Carving: 7,200 beams (2 mm, 120 mm cube) against the 9 views of a bundled
// capture, one thread and all threads. Facet grouping on the bracket's surface. The stripe's
// lit-pixel search over every laser frame of a capture. Each prints its rate and x_reference, its
// speed over the scalar reference on one thread, measured in the same run.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <memory>
#include <string_view>

#include <tbb/global_control.h>
#include <tbb/parallel_for.h>

#include "bench/bench_data.hpp"
#include "engine/carve/beam_volume.hpp"
#include "engine/carve/view_contour.hpp"
#include "engine/model/model_pipeline.hpp"
#include "engine/grasp/patches.hpp"
#include "engine/silhouette/silhouette.hpp"
#include "engine/carve/skip_field.hpp"
#include "kernels/dispatch.hpp"
#include "base/stopwatch.hpp"

using namespace beamgrasp;

namespace {

struct CarveScene {
  BeamModel model;
  std::vector<Silhouette> silhouettes;
  const Capture* capture;
};

const CarveScene& scene(const std::string& name, double beam) {
  static std::map<std::pair<std::string, double>, CarveScene> cache;
  auto key = std::make_pair(name, beam);
  auto it = cache.find(key);
  if (it == cache.end()) {
    const Capture& c = bench::bundled(name);
    it = cache.emplace(key, CarveScene{make_beam_model(c.workspace, beam), extract_silhouettes(c, {}), &c}).first;
  }
  return it->second;
}

void carve_all(const CarveScene& s, const CarveSettings& cs, BeamData& d) {
  if (cs.method == CarveMethod::Contour) {
    // As ModelStream::add_views does it: every view's sub-pixel boundary (the silhouettes carry
    // their coverage), undistortion (by the variant's kernel) and bins on every core (inside the
    // timing: they are the carve's cost), then the beams view by view.
    const size_t n = s.capture->views.size();
    std::vector<std::unique_ptr<ViewContour>> contours(n);
    tbb::parallel_for(size_t(0), n, [&](size_t i) {
      const View& v = s.capture->views[i];
      contours[i] = std::make_unique<ViewContour>(view_contour(s.capture->camera_of(v), v.camera_from_world,
                                                               s.silhouettes[i].mask, s.capture->outside_image, s.model,
                                                               cs.min_depth, s.silhouettes[i].coverage, *cs.kernels));
    });
    for (size_t i = 0; i < n; ++i) carve_view_contour(s.model, *contours[i], cs, d);
    return;
  }
  for (size_t i = 0; i < s.capture->views.size(); ++i) {
    const View& v = s.capture->views[i];
    const kernels::SilhouetteView sv =
        kernel_view(s.capture->camera_of(v), v.camera_from_world, s.silhouettes[i].mask, s.capture->outside_image);
    if (cs.skip) {
      // The skip field is part of the kernel's cost: built here, per view, inside the timing.
      const SkipFieldImage field = make_skip_field(s.silhouettes[i].mask, s.capture->outside_image, sv.camera);
      const kernels::SkipField f = field.field();
      carve_view(s.model, sv, cs, d, &f);
    } else {
      carve_view(s.model, sv, cs, d);
    }
  }
}

// The named variant, or nullptr after marking the benchmark skipped when this CPU lacks it.
// "active" is the run-time choice (what the pipeline runs here: BEAMGRASP_KERNELS or the best
// variant this CPU supports).
const kernels::KernelSet* supported_or_skip(benchmark::State& state, const char* variant) {
  const kernels::KernelSet* k =
      std::string_view(variant) == "active" ? &kernels::active_kernels() : kernels::find_kernel_set(variant);
  if (!k) state.SkipWithError("variant not supported on this CPU");
  return k;
}

// Seconds per run of `run`, the best of five: the reference's time, measured once outside any
// benchmark's timing, so every variant can print its ratio to it (x_reference) from the same run.
template <class Run>
double best_seconds(Run run) {
  double best = 1e30;
  for (int i = 0; i < 5; ++i) {
    const Stopwatch watch;
    run();
    best = std::min(best, watch.seconds());
  }
  return best;
}

// The counter that prints reference_seconds / (this benchmark's seconds per iteration).
benchmark::Counter ratio_to(double reference_seconds) {
  return benchmark::Counter(reference_seconds, benchmark::Counter::kIsIterationInvariantRate);
}

// One thread of a method's scalar reference, timed once per method: the lattice's is every
// variant's x_reference, the contour carve's its variants' x_contour_reference.
double reference_seconds(const CarveScene& s, CarveMethod method) {
  static std::map<CarveMethod, double> cache;
  if (auto it = cache.find(method); it != cache.end()) return it->second;
  tbb::global_control one(tbb::global_control::max_allowed_parallelism, 1);
  CarveSettings cs;
  cs.method = method;
  cs.kernels = kernels::find_kernel_set("reference");
  const BeamData whole(s.model);
  BeamData d(s.model);
  return cache[method] = best_seconds([&] {
    d = whole;
    carve_all(s, cs, d);
  });
}

void BM_Carve(benchmark::State& state, const char* variant, int threads, bool skip = false,
              CarveMethod method = CarveMethod::Lattice) {
  const kernels::KernelSet* k = supported_or_skip(state, variant);
  if (!k) return;
  tbb::global_control control(tbb::global_control::max_allowed_parallelism, threads);
  const CarveScene& s = scene("bracket-tilted", 2.0);
  CarveSettings cs;
  cs.method = method;
  cs.kernels = k;
  cs.skip = skip;
  // The beams start whole each iteration: copied from a whole set (a copy into storage already
  // paged in, 1.8 MB at 2 mm), not allocated, so the allocator's first touches are not timed.
  const BeamData whole(s.model);
  BeamData d(s.model);
  for (auto _ : state) {
    d = whole;
    carve_all(s, cs, d);
    benchmark::DoNotOptimize(d.count.data());
  }
  state.counters["beams_per_s"] = benchmark::Counter(double(s.model.beam_count()) * double(state.iterations()),
                                                     benchmark::Counter::kIsRate);
  state.counters["views"] = double(s.capture->views.size());
  state.counters["x_reference"] = ratio_to(reference_seconds(s, CarveMethod::Lattice));  // the 1-thread dense lattice reference
  if (method == CarveMethod::Contour) state.counters["x_contour_reference"] = ratio_to(reference_seconds(s, CarveMethod::Contour));
}

}  // namespace

BENCHMARK_CAPTURE(BM_Carve, reference_1thread, "reference", 1)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Carve, sse42_1thread, "sse4.2", 1)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Carve, avx2_1thread, "avx2", 1)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Carve, avx512_1thread, "avx512", 1)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Carve, reference_2threads, "reference", 2)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Carve, avx512_2threads, "avx512", 2)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Carve, active_2threads, "active", 2)->Unit(benchmark::kMillisecond);
// The exact skipping kernel (kernels/carve_skip.hpp), its dense stretches on the given variant.
BENCHMARK_CAPTURE(BM_Carve, skip_reference_1thread, "reference", 1, true)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Carve, skip_avx512_1thread, "avx512", 1, true)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Carve, skip_avx512_2threads, "avx512", 2, true)->Unit(benchmark::kMillisecond);
// The contour carve (kernels/contour_carve.hpp), boundary extraction and binning included.
BENCHMARK_CAPTURE(BM_Carve, contour_reference_1thread, "reference", 1, false, CarveMethod::Contour)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Carve, contour_avx2_1thread, "avx2", 1, false, CarveMethod::Contour)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Carve, contour_avx512_1thread, "avx512", 1, false, CarveMethod::Contour)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Carve, contour_reference_2threads, "reference", 2, false, CarveMethod::Contour)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Carve, contour_avx512_2threads, "avx512", 2, false, CarveMethod::Contour)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Carve, contour_active_2threads, "active", 2, false, CarveMethod::Contour)
    ->Unit(benchmark::kMillisecond);

namespace {

// The paper's facet grouping (III.A) per variant, on the smoothed model surface of the tilted
// bracket; facets per second.
void BM_FacetGroup(benchmark::State& state, const char* variant) {
  const kernels::KernelSet* k = supported_or_skip(state, variant);
  if (!k) return;
  static const std::vector<double>* soa = [] {
    const ModelResult m = build_model(bench::bundled("bracket-tilted"), {});
    const Facets f = facet_geometry(smooth_surface(m.mesh, 10));
    auto* v = new std::vector<double>[4];
    for (size_t i = 0; i < f.normal.size(); ++i) {
      v[0].push_back(f.normal[i].x());
      v[1].push_back(f.normal[i].y());
      v[2].push_back(f.normal[i].z());
      v[3].push_back(f.offset[i]);
    }
    return v;
  }();
  const int n = int(soa[0].size());
  std::vector<int> labels(n);
  auto group = [&](kernels::FacetJoinTest join) {
    return kernels::group_facets_with(join, soa[0].data(), soa[1].data(), soa[2].data(), soa[3].data(), n,
                                      std::cos(12 * 3.14159265358979 / 180), 2.0, labels.data());
  };
  static const double reference_s = best_seconds([&] { group(kernels::facet_join_ref); });
  for (auto _ : state) benchmark::DoNotOptimize(group(k->facet_join));
  state.counters["x_reference"] = ratio_to(reference_s);
  state.counters["facets"] = n;
  state.counters["facets_per_s"] = benchmark::Counter(double(n) * double(state.iterations()), benchmark::Counter::kIsRate);
}

}  // namespace

BENCHMARK_CAPTURE(BM_FacetGroup, reference, "reference")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_FacetGroup, sse42, "sse4.2")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_FacetGroup, avx2, "avx2")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_FacetGroup, avx512, "avx512")->Unit(benchmark::kMillisecond);

namespace {

// II.F's lit-pixel search (kernels/stripe.hpp) per variant, alone: every row of every laser frame
// of the tilted bracket; pixels per second.
void BM_StripeLitPixels(benchmark::State& state, const char* variant) {
  const kernels::KernelSet* k = supported_or_skip(state, variant);
  if (!k) return;
  const Capture& c = bench::bundled("bracket-tilted");
  auto scan = [&](kernels::FirstLitPixel search) {
    long lit = 0;
    for (const View& f : c.laser->frames)
      for (int y = 0; y < f.image.rows; ++y) {
        const unsigned char* row = f.image.ptr<unsigned char>(y);
        for (int x = search(row, f.image.cols, 0, 20); x < f.image.cols; x = search(row, f.image.cols, x + 1, 20)) ++lit;
      }
    return lit;
  };
  static const double reference_s = best_seconds([&] { benchmark::DoNotOptimize(scan(kernels::first_lit_pixel_ref)); });
  for (auto _ : state) benchmark::DoNotOptimize(scan(k->first_lit_pixel));
  const double pixels = double(c.laser->frames.size()) * 640.0 * 480.0;
  state.counters["pixels_per_s"] = benchmark::Counter(pixels * double(state.iterations()), benchmark::Counter::kIsRate);
  state.counters["x_reference"] = ratio_to(reference_s);
}

}  // namespace

BENCHMARK_CAPTURE(BM_StripeLitPixels, reference, "reference")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_StripeLitPixels, sse42, "sse4.2")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_StripeLitPixels, avx2, "avx2")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_StripeLitPixels, avx512, "avx512")->Unit(benchmark::kMillisecond);
