// CSV reading rate of the survey, inclinometer and raw-tool readers, from memory (the text is
// built once; each iteration parses all of it). Target: >= 300 MB/s per core for every reader
// (the sensor-log reader is measured end to end by scripts/bench).
//
//   build/bench_readers
#include "eou/io/inclinometer.hpp"
#include "eou/io/raw_survey_csv.hpp"
#include "eou/io/survey_csv.hpp"

#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdio>
#include <istream>
#include <random>
#include <streambuf>
#include <string>

namespace {

// The survey scripts/make-survey writes: md (10 m), inc and azi with six decimals.
std::string survey_text(int n) {
    std::string s = "# well: synthetic benchmark well\n# latitude_deg: 60\n# btotal_nT: 50000\n"
                    "# dip_deg: 72\n# declination_deg: -4\nmd,inc,azi\n";
    char row[96];
    for (int k = 0; k < n; ++k) {
        const double md = 10.0 * k;
        double inc = std::min(0.03 * k, 85.0) + 2 * std::sin(0.001 * md);
        if (k == 0 || inc < 0) inc = 0;
        double azi = 30 + 0.01 * k;
        azi -= 360 * std::floor(azi / 360);
        std::snprintf(row, sizeof row, "%d,%.6f,%.6f\n", 10 * k, inc, azi);
        s += row;
    }
    return s;
}

// An A0/A180 inclinometer log as scripts/make-logs --format a0a180 writes it: readings every
// 0.5 m, G = 25000, a bias per axis and 2 probe units of noise on every reading (so about 0.3 %
// of the checksums lie beyond 3 sigma and are flagged, with a warning each, as in a real log).
std::string a0a180_text(int n) {
    std::string s = "# hole: H1\n# interval: 0.5 m\ndepth,A0,A180,B0,B180\n";
    char row[96];
    std::mt19937_64 rng(1);
    std::normal_distribution<double> noise(0.0, 2.0);
    for (int k = 1; k <= n; ++k) {
        const double a = 75 * std::sin(0.01 * k), b = 40 * std::cos(0.013 * k);
        std::snprintf(row, sizeof row, "%.1f,%.2f,%.2f,%.2f,%.2f\n", 0.5 * k, a + 6 + noise(rng),
                      -a + 6 + noise(rng), b - 3 + noise(rng), -b - 3 + noise(rng));
        s += row;
    }
    return s;
}

// A raw tool log: md and an accelerometer and magnetometer triad per station.
std::string raw_text(int n) {
    std::string s = "md_m,gx_mps2,gy_mps2,gz_mps2,bx_nT,by_nT,bz_nT\n";
    char row[160];
    for (int k = 0; k < n; ++k) {
        const double t = 0.001 * k;
        std::snprintf(row, sizeof row, "%d,%.5f,%.5f,%.5f,%.1f,%.1f,%.1f\n", 10 * k + 10,
                      0.3 * std::sin(t), 0.2 * std::cos(t), 9.79, 18000 * std::cos(t),
                      18000 * std::sin(t), 47000.0);
        s += row;
    }
    return s;
}

// An istream over the text itself (an istringstream would copy it every iteration).
// Seekable like a file stream (a reader may ask for the size), never written.
struct ViewBuf : std::streambuf {
    explicit ViewBuf(const std::string& s) {
        char* p = const_cast<char*>(s.data());
        setg(p, p, p + s.size());
    }
    pos_type seekoff(off_type off, std::ios_base::seekdir dir, std::ios_base::openmode) override {
        const off_type base = dir == std::ios_base::beg ? 0
                              : dir == std::ios_base::cur ? gptr() - eback()
                                                          : egptr() - eback();
        const off_type at = base + off;
        if (at < 0 || at > egptr() - eback()) return pos_type(off_type(-1));
        setg(eback(), eback() + at, egptr());
        return pos_type(at);
    }
    pos_type seekpos(pos_type pos, std::ios_base::openmode which) override {
        return seekoff(off_type(pos), std::ios_base::beg, which);
    }
};

template <class Read> void run(benchmark::State& state, const std::string& text, Read read) {
    for (auto _ : state) {
        ViewBuf buf(text);
        std::istream in(&buf);
        benchmark::DoNotOptimize(read(in));
    }
    state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations()) *
                            static_cast<std::int64_t>(text.size()));
}

void BM_SurveyCsv(benchmark::State& state) {
    const std::string text = survey_text(static_cast<int>(state.range(0)));
    run(state, text, [](std::istream& in) {
        return eou::io::read_survey_csv(in, "bench.csv").survey.md.size();
    });
}

// An a0a180 log read and desurveyed (io::read_inclinometer_log): the reading below plus the
// mathematics of eou/inclinometer.hpp (checksums, the displacement profile, two directions per
// station).
void BM_InclinometerA0A180Desurvey(benchmark::State& state) {
    const std::string text = a0a180_text(static_cast<int>(state.range(0)));
    run(state, text, [](std::istream& in) {
        return eou::io::read_inclinometer_log(in, "bench.csv").survey.md.size();
    });
}

// The same log read to its rows (io::read_log_readings), without the desurvey: the CSV reading
// alone.
void BM_InclinometerA0A180Read(benchmark::State& state) {
    const std::string text = a0a180_text(static_cast<int>(state.range(0)));
    run(state, text, [](std::istream& in) {
        return eou::io::read_log_readings(in, "bench.csv").probe.depth.size();
    });
}

// One reading at a time, as `eou survey --raw` streams them (the whole-log form adds a vector of
// ~100 bytes per reading).
// The same reader on a survey-format log (md, inc, azi): the reading without the A0/A180
// desurvey.
void BM_InclinometerSurvey(benchmark::State& state) {
    const std::string text = "# hole: H1\n" + survey_text(static_cast<int>(state.range(0)));
    run(state, text, [](std::istream& in) {
        return eou::io::read_inclinometer_log(in, "bench.csv").survey.md.size();
    });
}

void BM_RawSurveyCsv(benchmark::State& state) {
    const std::string text = raw_text(static_cast<int>(state.range(0)));
    run(state, text, [](std::istream& in) {
        eou::io::RawSurveyReader reader(in, "bench.csv");
        eou::io::RawReading r;
        double sum = 0;
        while (reader.next(r)) sum += r.g[2];
        return sum;
    });
}

BENCHMARK(BM_SurveyCsv)->Arg(1'000'000)->Unit(benchmark::kMillisecond)->MinTime(2);
BENCHMARK(BM_InclinometerA0A180Desurvey)->Arg(1'000'000)->Unit(benchmark::kMillisecond)->MinTime(2);
BENCHMARK(BM_InclinometerA0A180Read)->Arg(1'000'000)->Unit(benchmark::kMillisecond)->MinTime(2);
BENCHMARK(BM_InclinometerSurvey)->Arg(1'000'000)->Unit(benchmark::kMillisecond)->MinTime(2);
BENCHMARK(BM_RawSurveyCsv)->Arg(1'000'000)->Unit(benchmark::kMillisecond)->MinTime(2);

} // namespace
BENCHMARK_MAIN();
