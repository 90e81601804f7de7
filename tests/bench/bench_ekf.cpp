// Benchmark of the target: 1,000 Monte-Carlo runs of the 620 s thesis scenario at 1.9 Hz
// (models/ekf/thesis-lab.yaml, continuous updates, one node) in <= 2 s on one core.
//   cmake --build build -j2 --target bench_ekf && ./build/bench_ekf --benchmark_filter=Thesis
#include "eou/ekf_sim.hpp"
#include "eou/io/ekf_scenario.hpp"

#include <benchmark/benchmark.h>

#include <string>

namespace {

// A file of the repository (EOU_BENCH_SOURCE_DIR, set by CMake: __FILE__ is relative when the
// build goes through ccache with CCACHE_BASEDIR).
std::string repo_file(const std::string &rel) { return std::string(EOU_BENCH_SOURCE_DIR) + "/" + rel; }

void run_thesis(benchmark::State &state, const char *schedule) {
    const eou::ekf::Scenario sc =
        eou::io::read_ekf_scenario_file(repo_file("models/ekf/thesis-lab.yaml"));
    eou::ekf::RunOptions o;
    o.schedule = eou::ekf::parse_schedule(schedule);
    o.runs = static_cast<int>(state.range(0));
    o.seed = 1;
    double sink = 0.0;
    for (auto _ : state) {
        const auto r = eou::ekf::simulate(sc, o);
        sink += r.nodes[0].rms_azimuth;
        benchmark::DoNotOptimize(sink);
    }
    state.counters["filter_steps_per_s"] = benchmark::Counter(
        static_cast<double>(state.range(0)) * 1178.0 * static_cast<double>(o.schedule.nodes),
        benchmark::Counter::kIsIterationInvariantRate);
}

void BM_ThesisContinuous(benchmark::State &s) {
    run_thesis(s, "continuous");
}
void BM_ThesisBurst(benchmark::State &s) {
    run_thesis(s, "burst:20s/10s");
}
void BM_ThesisChain3(benchmark::State &s) {
    run_thesis(s, "chain:3");
}

BENCHMARK(BM_ThesisContinuous)->Arg(1000)->Unit(benchmark::kMillisecond)->MeasureProcessCPUTime();
BENCHMARK(BM_ThesisBurst)->Arg(1000)->Unit(benchmark::kMillisecond)->MeasureProcessCPUTime();
BENCHMARK(BM_ThesisChain3)->Arg(100)->Unit(benchmark::kMillisecond)->MeasureProcessCPUTime();

} // namespace

BENCHMARK_MAIN();
