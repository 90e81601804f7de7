// Allan deviation throughput (targets: OADEV of 1e7 samples at octave tau <= 0.16 s on
// one core; 1e8 samples without running out of memory).
//
//   build-allan/bench_allan --benchmark_min_time=1s
//
// Each iteration starts from the rate record: rate -> phase integration (into a reused buffer)
// plus every octave tau. BM_first_touch measures what this machine charges for writing freshly
// allocated memory (firecracker VMs: ~3 ms per MB), which a fresh buffer per call would add.
#include "eou/allan.hpp"

#include <benchmark/benchmark.h>

#include <memory>
#include <random>
#include <vector>

namespace {

const std::vector<double> &white_rate(std::size_t n) {
    static std::vector<double> data;
    if (data.size() != n) {
        data.clear();
        data.shrink_to_fit();
        data.reserve(n + 1);
        data.resize(n);
        std::mt19937_64 gen(12345);
        std::normal_distribution<double> g(0.0, 0.01);
        for (double &v : data)
            v = 0.005 + g(gen);
    }
    return data;
}

void run(benchmark::State &state, eou::allan::Estimator e) {
    const auto n = static_cast<std::size_t>(state.range(0));
    const auto &y = white_rate(n);
    const auto factors =
        eou::allan::averaging_factors(eou::allan::TauSet::Octave, static_cast<std::int64_t>(n + 1));
    std::vector<double> x;
    eou::allan::rate_to_phase(y, 0.01, x); // touch the buffer once
    for (auto _ : state) {
        eou::allan::rate_to_phase(y, 0.01, x);
        auto pts = eou::allan::deviations(x, 0.01, e, factors);
        benchmark::DoNotOptimize(pts.data());
    }
    state.counters["taus"] = static_cast<double>(factors.size());
    state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()) *
                            static_cast<std::int64_t>(n));
}

void BM_oadev_octave(benchmark::State &s) {
    run(s, eou::allan::Estimator::Oadev);
}
void BM_adev_octave(benchmark::State &s) {
    run(s, eou::allan::Estimator::Adev);
}
void BM_mdev_octave(benchmark::State &s) {
    run(s, eou::allan::Estimator::Mdev);
}

// 1e8 samples in 0.8 GB: the rate record is integrated in its own storage.
void BM_oadev_octave_in_place(benchmark::State &state) {
    const auto n = static_cast<std::size_t>(state.range(0));
    for (auto _ : state) {
        state.PauseTiming();
        std::vector<double> y;
        y.reserve(n + 1);
        y = white_rate(n);
        state.ResumeTiming();
        const auto x = eou::allan::rate_to_phase_in_place(std::move(y), 0.01);
        const auto factors = eou::allan::averaging_factors(eou::allan::TauSet::Octave,
                                                           static_cast<std::int64_t>(x.size()));
        auto pts = eou::allan::deviations(x, 0.01, eou::allan::Estimator::Oadev, factors);
        benchmark::DoNotOptimize(pts.data());
    }
    state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()) *
                            static_cast<std::int64_t>(n));
}

// Lag-1 noise identification at every octave tau (what `eou allan` does without --alpha).
void BM_noise_id_octave(benchmark::State &state) {
    const auto n = static_cast<std::size_t>(state.range(0));
    std::vector<double> x;
    eou::allan::rate_to_phase(white_rate(n), 0.01, x);
    const auto factors = eou::allan::averaging_factors(eou::allan::TauSet::Octave,
                                                       static_cast<std::int64_t>(x.size()));
    for (auto _ : state) {
        auto alphas = eou::allan::identify_noise_all(x, factors);
        benchmark::DoNotOptimize(alphas.data());
    }
    state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()) *
                            static_cast<std::int64_t>(n));
}

void BM_first_touch(benchmark::State &state) {
    const auto n = static_cast<std::size_t>(state.range(0));
    for (auto _ : state) {
        std::unique_ptr<double[]> p(new double[n]);
        for (std::size_t i = 0; i < n; ++i)
            p[i] = static_cast<double>(i);
        benchmark::DoNotOptimize(p.get());
    }
}

BENCHMARK(BM_oadev_octave)->Arg(10'000'000)->Arg(100'000'000)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_adev_octave)->Arg(10'000'000)->Arg(100'000'000)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_mdev_octave)->Arg(10'000'000)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_oadev_octave_in_place)->Arg(10'000'000)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_noise_id_octave)->Arg(10'000'000)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_first_touch)->Arg(10'000'000)->Unit(benchmark::kMillisecond);

} // namespace

BENCHMARK_MAIN();
