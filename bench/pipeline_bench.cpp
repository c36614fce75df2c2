// Each stage and the whole pipeline on the bundled captures, from decoded images in memory to a
// written grasp.json, against the paper's Table 1 (2.18 s nut, 3.74 s bracket) and its 4 s budget;
// a sweep over beam sizes; peak resident memory.
#include <benchmark/benchmark.h>

#include <filesystem>
#include <sys/resource.h>

#include <tbb/global_control.h>

#include "bench/bench_data.hpp"
#include "engine/grasp/grasp.hpp"
#include "engine/laser/laser.hpp"
#include "engine/laser/laser_carve.hpp"
#include "engine/model/model_mesh.hpp"
#include "engine/model/model_pipeline.hpp"
#include "engine/pipeline/plan_capture.hpp"
#include "io/grasp_io.hpp"
#include "base/stopwatch.hpp"

using namespace beamgrasp;

namespace {

double peak_rss_mb() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return double(u.ru_maxrss) / 1024.0;
}

// II.F's stripe search over every laser frame of a capture: the plain column scan (the
// specification) against the fast one (OpenCV's vectorised dominance, lit pixels found row by row).
void BM_StripePeaks(benchmark::State& state, const char* name, bool reference) {
  const Capture& c = bench::bundled(name);
  size_t peaks = 0;
  for (auto _ : state)
    for (const View& f : c.laser->frames) peaks += (reference ? find_stripe_peaks_ref(f.image) : find_stripe_peaks(f.image)).size();
  benchmark::DoNotOptimize(peaks);
  state.counters["frames_per_s"] =
      benchmark::Counter(double(c.laser->frames.size()) * double(state.iterations()), benchmark::Counter::kIsRate);
}

void BM_EndToEnd(benchmark::State& state, const char* name, double paper_s, CarveMethod method = kDefaultCarve) {
  const Capture& c = bench::bundled(name);
  ModelSettings ms;
  ms.carve.method = method;
  ms.beam_size = double(state.range(0)) / 100.0;
  const auto out = std::filesystem::temp_directory_path() / "beamgrasp-bench-grasp.json";
  ModelTimings last;
  double plan_ms = 0, model_ms = 0;
  for (auto _ : state) {
    const Stopwatch modelling;
    const ModelResult m = build_model(c, ms);
    model_ms = modelling.ms();
    const Stopwatch planning;
    const PlanResult p = plan_grasp(m.mesh, Gripper{}, PlanSettings{});
    plan_ms = planning.ms();
    io::GraspFileInputs in;
    in.plan = &p;
    io::write_grasp_file(out, in);
    last = m.ms;
  }
  state.counters["beam_mm"] = ms.beam_size;
  state.counters["silhouettes_ms"] = last.silhouettes;
  state.counters["carve_ms"] = last.carve;
  state.counters["laser_ms"] = last.laser;
  state.counters["combine_ms"] = last.combine;
  state.counters["mesh_ms"] = last.mesh;
  state.counters["plan_ms"] = plan_ms;
  // What build_model spends outside its stages: setting up and copying the beam data.
  state.counters["model_other_ms"] =
      model_ms - (last.silhouettes + last.carve + last.laser + last.combine + last.mesh);
  state.counters["paper_s"] = paper_s;
  state.counters["peak_rss_MB"] = peak_rss_mb();
  // Runs per second times the paper's seconds: how many times faster than Table 1 (and the budget).
  state.counters["x_paper"] = benchmark::Counter(paper_s * double(state.iterations()), benchmark::Counter::kIsRate);
  state.counters["x_budget_4s"] = benchmark::Counter(4.0 * double(state.iterations()), benchmark::Counter::kIsRate);
  std::filesystem::remove(out);
}

}  // namespace

namespace {

// III.A-B alone: the grasp plan on the model of a bundled capture (modelled once, at the beam
// size in hundredths of a mm).
void BM_Plan(benchmark::State& state, const char* name, bool silhouette_vertices = false) {
  ModelSettings ms;
  ms.beam_size = double(state.range(0)) / 100.0;
  ms.silhouette_vertices = silhouette_vertices;
  const ModelResult m = build_model(bench::bundled(name), ms);
  size_t found = 0;
  for (auto _ : state) found += plan_grasp(m.mesh, Gripper{}, PlanSettings{}).grasps.size();
  benchmark::DoNotOptimize(found);
  state.counters["facets"] = double(m.mesh.triangles.size());
}

// The surface of the combined model (modelled once, at the beam size in hundredths of a mm):
// through the interval ends alone, or with the vertices between beam rows placed on the
// silhouettes (ModelSettings::silhouette_vertices).
void BM_Mesh(benchmark::State& state, const char* name, bool silhouette_vertices) {
  const Capture& c = bench::bundled(name);
  ModelSettings ms;
  ms.beam_size = double(state.range(0)) / 100.0;
  const ModelResult m = build_model(c, ms);
  const std::vector<kernels::SilhouetteView> views =
      silhouette_vertices ? kernel_views(c, m.silhouettes) : std::vector<kernels::SilhouetteView>{};
  size_t facets = 0;
  for (auto _ : state) facets = extract_model_mesh(m.beams, m.combined, views).triangles.size();
  state.counters["facets"] = double(facets);
}

// II.G, full mode: the laser's carving of the silhouette model (the evidence gathered once), with
// the proof between neighbouring sheets and without it (max_sheet_gap 0), in the same run.
void BM_LaserCarve(benchmark::State& state, const char* name, bool between_sheets) {
  const Capture& c = bench::bundled(name);
  const ModelResult m = build_model(c, {});
  const LaserEvidence ev = gather_laser_evidence(c, m.laser);
  LaserCarveSettings s;
  if (!between_sheets) s.max_sheet_gap = 0;
  int carved = 0;
  for (auto _ : state) {
    BeamData d = m.silhouette_only.with_room();
    carved += laser_carve(m.beams, ev, s, d);
  }
  benchmark::DoNotOptimize(carved);
}

}  // namespace

// model.json's evidence (the surface's shares and the unobserved volume) at 2, 0.5 and 0.25 mm
// beams: at 0.25 mm it once took minutes where the model took under a second.
void BM_ModelEvidence(benchmark::State& state, const char* name) {
  const Capture& c = bench::bundled(name);
  ModelSettings ms;
  ms.beam_size = double(state.range(0)) / 100.0;
  const ModelResult m = build_model(c, ms);
  double unobserved = 0;
  for (auto _ : state) {
    const ModelEvidence e = model_evidence(c, m);
    benchmark::DoNotOptimize(e);  // the const form: the read-write one clobbers a double with GCC 12
    unobserved = e.volume.unobserved_mm3;
  }
  state.counters["beam_mm"] = ms.beam_size;
  state.counters["facets"] = double(m.mesh.triangles.size());
  state.counters["unobserved_mm3"] = unobserved;
}
BENCHMARK_CAPTURE(BM_ModelEvidence, hexnut_tilted, "hexnut-tilted")
    ->Arg(200)->Arg(50)->Arg(25)->Unit(benchmark::kMillisecond)->Iterations(1);
BENCHMARK_CAPTURE(BM_LaserCarve, bracket_tilted, "bracket-tilted", true)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_LaserCarve, bracket_tilted_sheets_only, "bracket-tilted", false)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Plan, bracket_tilted, "bracket-tilted")->Arg(200)->Arg(50)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Plan, hexnut_flat, "hexnut-flat")->Arg(200)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Plan, bracket_tilted_silhouette_vertices, "bracket-tilted", true)->Arg(200)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Mesh, bracket_tilted_ends, "bracket-tilted", false)->Arg(200)->Arg(50)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Mesh, bracket_tilted_silhouette_vertices, "bracket-tilted", true)->Arg(200)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_StripePeaks, bracket_tilted_reference, "bracket-tilted", true)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_StripePeaks, bracket_tilted_fast, "bracket-tilted", false)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_EndToEnd, hexnut_flat, "hexnut-flat", 2.18)->Arg(200)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_EndToEnd, hexnut_tilted, "hexnut-tilted", 2.18)->Arg(200)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_EndToEnd, bracket_flat, "bracket-flat", 3.74)->Arg(200)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_EndToEnd, bracket_tilted, "bracket-tilted", 3.74)
    ->Arg(400)->Arg(200)->Arg(100)->Arg(50)->Unit(benchmark::kMillisecond);
// The same with the lattice carve (the paper's; the default is the contour carve).
BENCHMARK_CAPTURE(BM_EndToEnd, bracket_tilted_lattice, "bracket-tilted", 3.74, CarveMethod::Lattice)
    ->Arg(200)->Arg(50)->Unit(benchmark::kMillisecond);

namespace {

// Streaming: every view and all but the last laser frame have arrived; the time from the last
// frame's arrival to the finished model (and the planned grasp) is the latency the arm waits.
void BM_LatencyAfterLastFrame(benchmark::State& state, const char* name) {
  const Capture& c = bench::bundled(name);
  const size_t nf = c.laser->frames.size();
  double split[4] = {0, 0, 0, 0};
  for (auto _ : state) {
    state.PauseTiming();
    ModelStream stream(c, {});
    for (size_t i = 0; i < c.views.size(); ++i) stream.add_view(i, c.views[i]);
    for (size_t i = 0; i + 1 < nf; ++i) stream.add_laser_frame(i, c.laser->frames[i]);
    state.ResumeTiming();
    const Stopwatch t;
    stream.add_laser_frame(nf - 1, c.laser->frames[nf - 1]);
    const double frame_ms = t.ms();
    const ModelResult m = stream.finish();
    const double finish_ms = t.ms();
    const PlanResult p = plan_grasp(m.mesh, Gripper{}, PlanSettings{});
    benchmark::DoNotOptimize(p.grasps.data());
    // Where the latency goes: the last frame (triangulated and proven), finish() (of it, the mesh),
    // the plan; means over the iterations.
    split[0] += frame_ms;
    split[1] += finish_ms - frame_ms;
    split[2] += m.ms.mesh;
    split[3] += t.ms() - finish_ms;
  }
  const char* names[4] = {"last_frame_ms", "finish_ms", "mesh_ms", "plan_ms"};
  for (int k = 0; k < 4; ++k) state.counters[names[k]] = split[k] / double(state.iterations());
}

}  // namespace

BENCHMARK_CAPTURE(BM_LatencyAfterLastFrame, hexnut_tilted, "hexnut-tilted")->Unit(benchmark::kMillisecond);

namespace {

// The whole streamed model: every view and laser frame added one at a time (decoded already), then
// finish(). bench/python_stream_bench.py times the same calls from Python against this.
void BM_StreamCapture(benchmark::State& state, const char* name) {
  const Capture& c = bench::bundled(name);
  for (auto _ : state) {
    ModelStream stream(c, {});
    for (size_t i = 0; i < c.views.size(); ++i) stream.add_view(i, c.views[i]);
    for (size_t i = 0; i < c.laser->frames.size(); ++i) stream.add_laser_frame(i, c.laser->frames[i]);
    benchmark::DoNotOptimize(stream.finish().mesh.triangles.size());
  }
}

}  // namespace

BENCHMARK_CAPTURE(BM_StreamCapture, hexnut_tilted, "hexnut-tilted")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_StreamCapture, bracket_tilted, "bracket-tilted")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_LatencyAfterLastFrame, bracket_tilted, "bracket-tilted")->Unit(benchmark::kMillisecond);

namespace {

// II.D alone: every view's silhouette of a bundled capture, on the given number of threads.
void BM_Silhouettes(benchmark::State& state, const char* name) {
  const Capture& c = bench::bundled(name);
  tbb::global_control control(tbb::global_control::max_allowed_parallelism, int(state.range(0)));
  for (auto _ : state) benchmark::DoNotOptimize(extract_silhouettes(c, {}).size());
  state.counters["views"] = double(c.views.size());
  // The images' size, so the time reads per megapixel (issue 42's limit is the 9 views in 3 ms).
  double megapixels = 0;
  for (const View& v : c.views) {
    const CameraModel& cam = c.camera_of(v);
    megapixels += double(cam.width) * double(cam.height) / 1e6;
  }
  state.counters["megapixels"] = megapixels;
  state.counters["s_per_megapixel"] =
      benchmark::Counter(megapixels, benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}

}  // namespace

BENCHMARK_CAPTURE(BM_Silhouettes, bracket_tilted, "bracket-tilted")->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond);
