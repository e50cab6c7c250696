// Micro-benchmarks (Google Benchmark; not run by ctest): visibility segments per second, an
// oracle's evaluation per link, and gathering per link, on the embedded Cornell box; reading
// MGF scenes (RenderPark's office from ../shared, target under 1 s with its tessellation).
//   build/bin/hrad_benchmarks [--benchmark_filter=...]

#include <benchmark/benchmark.h>
#include <tbb/global_control.h>

#include <filesystem>

#include "io/scene_reader.h"
#include "solver/oracle.h"
#include "solver/random.h"
#include "solver/ray_caster.h"
#include "solver/solver.h"

namespace hrad {
namespace {

const Scene& cornell_box() {
  static const Scene scene = read_scene("cornell_box");
  return scene;
}

void VisibilitySegments(benchmark::State& state) {
  tbb::global_control threads(tbb::global_control::max_allowed_parallelism, state.range(0));
  const RayCaster caster(cornell_box());
  const auto segments = random_surface_segments(cornell_box(), 1 << 16, 7);
  std::vector<std::uint8_t> blocked(segments.size());
  for (auto _ : state) {
    occluded_in_parallel(caster, segments, blocked);
    benchmark::DoNotOptimize(blocked.data());
  }
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(segments.size()));
}
BENCHMARK(VisibilitySegments)->Arg(1)->Arg(2)->UseRealTime();

// One oracle evaluation: its lines (rays included) and its geometric factor, for patch pairs.
void OracleEvaluation(benchmark::State& state, const char* name) {
  const Scene& scene = cornell_box();
  const RayCaster caster(scene);
  const auto oracle = make_oracle(name);
  const OracleSampling sampling = oracle->sampling();
  std::vector<std::pair<int, int>> pairs;
  for (int i = 0; i < static_cast<int>(scene.patches.size()); ++i)
    for (int j = 0; j < static_cast<int>(scene.patches.size()); ++j)
      if (can_interact(scene.patches[i], scene.patches[j])) pairs.emplace_back(i, j);
  std::uint64_t seed = 0;
  for (auto _ : state) {
    ++seed;
    for (auto [i, j] : pairs) {
      LinkSamples samples;
      if (sampling.points > 0)
        samples = sample_link_looking_again(scene.patches[i], i, scene.patches[j], j, sampling.points,
                                            sampling.lines_per_point, seed, caster);
      benchmark::DoNotOptimize(oracle->geometric_factor(
          element_oracle_input(scene.patches[i], scene.patches[j], scene.total_area, samples)));
    }
  }
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(pairs.size()));
}
BENCHMARK_CAPTURE(OracleEvaluation, tp, "tp");
BENCHMARK_CAPTURE(OracleEvaluation, ks, "ks");
BENCHMARK_CAPTURE(OracleEvaluation, rs, "rs");
BENCHMARK_CAPTURE(OracleEvaluation, ti, "ti");
BENCHMARK_CAPTURE(OracleEvaluation, is, "is");
BENCHMARK_CAPTURE(OracleEvaluation, mi, "mi");

// Gathering: a refined Cornell box's solve, timed per link and iteration (row corrections off,
// so that only the Jacobi gather and push-pull are measured).
void GatherPerLink(benchmark::State& state) {
  const RayCaster caster(cornell_box());
  SolveOptions options;
  options.oracle = "mi";
  options.eps = 2e-6;
  options.max_passes = 1;
  options.correct_rows = false;
  options.information_samples = 0;
  double seconds = 0, link_iterations = 0;
  for (auto _ : state) {
    const Solution s = solve(cornell_box(), caster, options);
    seconds += s.stats.solve_seconds;
    link_iterations += static_cast<double>(s.stats.links) * s.stats.iterations;
  }
  state.counters["ns_per_link_iteration"] = 1e9 * seconds / link_iterations;
}
BENCHMARK(GatherPerLink)->Unit(benchmark::kMillisecond)->Iterations(3);

// Reading and tessellating an MGF scene into patches, up to the ray caster's scene.
void ReadMgf(benchmark::State& state, const std::string& path) {
  if (path != "office" && !std::filesystem::exists(path)) {
    state.SkipWithError((path + " is not here").c_str());
    return;
  }
  for (auto _ : state) {
    const Scene scene = read_scene(path);
    benchmark::DoNotOptimize(scene.patches.data());
    state.counters["patches"] = static_cast<double>(scene.patches.size());
  }
}
BENCHMARK_CAPTURE(ReadMgf, renderpark_office, std::string(HRAD_SHARED_DIR) + "/scenes/mgf/office/office.mgf")
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(ReadMgf, hospital_ward, std::string(HRAD_SHARED_DIR) + "/scenes/mgf/hospital/main.mgf")
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(ReadMgf, embedded_office, std::string("office"))->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace hrad

BENCHMARK_MAIN();
