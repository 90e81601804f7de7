// Allan deviation against Stable32 reference tables (tests/data/allan/README.md) and against
// theory on synthetic records with known noise parameters.
#include "eou/allan.hpp"
#include "eou/error.hpp"
#include "eou/io/csv_tokenizer.hpp"
#include "eou/io/sensor_log.hpp"

#include "test_util.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <charconv>
#include <cstring>
#include <limits>
#include <type_traits>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <functional>
#include <optional>
#include <random>
#include <sstream>
#include <string>
#include <vector>

namespace {

using eou::test::scratch_dir;

using eou::allan::Estimator;

const std::string kData = std::string(EOU_SOURCE_DIR) + "/tests/data/allan/";

struct S32Row {
    int line = 0;
    std::int64_t m = 0;
    double tau = 0;
    std::int64_t terms = 0;
    int alpha = 0;
    double lo = 0, sigma = 0, hi = 0;
};

// Stable32 "Run" table: AF Tau # Alpha MinSigma Sigma MaxSigma; '#' lines are comments.
std::vector<S32Row> read_stable32(const std::string &path) {
    std::ifstream in(path);
    EXPECT_TRUE(in) << "cannot open " << path;
    std::vector<S32Row> rows;
    std::string line;
    int n = 0;
    while (std::getline(in, line)) {
        ++n;
        if (line.empty() || line[0] == '#')
            continue;
        std::istringstream ss(line);
        S32Row r;
        r.line = n;
        if (ss >> r.m >> r.tau >> r.terms >> r.alpha >> r.lo >> r.sigma >> r.hi)
            rows.push_back(r);
    }
    return rows;
}

// One number per line ('#' comments), as PHASE.DAT and pink_frequency.txt are.
std::vector<double> read_column(std::istream &in) {
    std::vector<double> v;
    std::string line;
    while (std::getline(in, line)) {
        if (line.empty() || line[0] == '#')
            continue;
        v.push_back(std::stod(line));
    }
    return v;
}

std::vector<double> read_column(const std::string &path) {
    std::ifstream in(path);
    EXPECT_TRUE(in) << "cannot open " << path;
    return read_column(in);
}

// Stable32 prints 5 significant digits: a value passes when it rounds to the printed one,
// i.e. |a - e| <= 1e-4 |e| (the "relative 1e-4"; half a unit in the 5th digit is 5e-5
// relative at worst, so 1e-4 leaves room for the printed rounding only).
constexpr double kRel = 1e-4;
// Confidence bounds: Stable32 prints them to 5 digits, but its EDF differs from our
// implementation of Greenhall & Riley (2004) by about 1 % (an EDF ratio ~1.012 on PHASE.DAT
// OADEV: Stable32's intervals are slightly narrower). The half-width of a 68 % interval scales
// as 1/sqrt(edf), so we accept the half-widths within kHalfWidthRel.
constexpr double kHalfWidthRel = 0.04; // worst seen: 3.1 % (GPS OADEV m = 8192)

void check_table(const std::string &file, const std::vector<double> &phase, double tau0,
                 Estimator e, bool check_bounds) {
    const auto rows = read_stable32(kData + file);
    ASSERT_FALSE(rows.empty()) << file;
    const auto n = static_cast<std::int64_t>(phase.size());
    int bounds_checked = 0;
    double worst = 0, worst_dev = 0;
    for (const S32Row &r : rows) {
        const auto p = eou::allan::deviation(phase, tau0, e, r.m);
        ASSERT_EQ(p.terms, r.terms) << file << ":" << r.line << ": terms at m = " << r.m;
        worst_dev = std::max(worst_dev, std::abs(p.deviation / r.sigma - 1));
        EXPECT_NEAR(p.deviation, r.sigma, kRel * r.sigma)
            << file << ":" << r.line << ": " << eou::allan::estimator_name(e) << " at m = " << r.m
            << " expected " << r.sigma << " actual " << p.deviation;
        if (!check_bounds || r.lo == 0)
            continue;
        const auto edf = eou::allan::edf_greenhall(e, r.alpha, r.m, n);
        ASSERT_TRUE(edf.has_value()) << file << ":" << r.line << ": no edf for alpha " << r.alpha;
        // The interval is compared by its half-widths (sigma - lo, hi - sigma) relative to
        // Stable32's: see kHalfWidthRel.
        const auto ci = eou::allan::chi2_interval(r.sigma, *edf);
        const double lo_w = r.sigma - r.lo, hi_w = r.hi - r.sigma;
        EXPECT_NEAR(r.sigma - ci.lo, lo_w, kHalfWidthRel * lo_w)
            << file << ":" << r.line << ": min sigma at m = " << r.m << " alpha " << r.alpha
            << " edf " << *edf << " expected " << r.lo << " actual " << ci.lo;
        EXPECT_NEAR(ci.hi - r.sigma, hi_w, kHalfWidthRel * hi_w)
            << file << ":" << r.line << ": max sigma at m = " << r.m << " alpha " << r.alpha
            << " edf " << *edf << " expected " << r.hi << " actual " << ci.hi;
        worst = std::max({worst, std::abs((r.sigma - ci.lo) / lo_w - 1),
                          std::abs((ci.hi - r.sigma) / hi_w - 1)});
        ++bounds_checked;
    }
    std::printf("%s: %zu rows, worst relative deviation error %.2e", file.c_str(), rows.size(),
                worst_dev);
    if (check_bounds) {
        EXPECT_GT(bounds_checked, 0);
        std::printf(", worst relative half-width error %.4f", worst);
    }
    std::printf("\n");
}

TEST(AllanStable32, PhaseDatAdev) {
    const auto x = read_column(kData + "PHASE.DAT");
    ASSERT_EQ(x.size(), 1001u);
    check_table("phase_dat_adev.txt", x, 1.0, Estimator::Adev, false);
    check_table("phase_dat_adev_octave.txt", x, 1.0, Estimator::Adev, false);
}

TEST(AllanStable32, PhaseDatOadev) {
    const auto x = read_column(kData + "PHASE.DAT");
    check_table("phase_dat_oadev.txt", x, 1.0, Estimator::Oadev, false);
    check_table("phase_dat_oadev_octave.txt", x, 1.0, Estimator::Oadev, true);
}

TEST(AllanStable32, PhaseDatMdev) {
    const auto x = read_column(kData + "PHASE.DAT");
    check_table("phase_dat_mdev.txt", x, 1.0, Estimator::Mdev, false);
    check_table("phase_dat_mdev_octave.txt", x, 1.0, Estimator::Mdev, true);
}

TEST(AllanStable32, PinkFrequency) {
    const auto y = read_column(kData + "pink_frequency.txt");
    ASSERT_EQ(y.size(), 10000u);
    // adev/oadev/mdev tables were run with tau0 = 42 s, the octave table with tau0 = 1 s.
    const auto x42 = eou::allan::rate_to_phase(y, 42.0);
    check_table("pink_adev.txt", x42, 42.0, Estimator::Adev, false);
    check_table("pink_oadev.txt", x42, 42.0, Estimator::Oadev, false);
    check_table("pink_mdev.txt", x42, 42.0, Estimator::Mdev, false);
    const auto x1 = eou::allan::rate_to_phase(y, 1.0);
    check_table("pink_oadev_octave.txt", x1, 1.0, Estimator::Oadev, true);
}

std::vector<double> read_gps() {
    const std::string cmd = "gzip -dc '" + kData + "gps_1pps_phase_data.txt.gz'";
    FILE *f = popen(cmd.c_str(), "r");
    if (!f)
        return {};
    std::string text;
    char buf[65536];
    for (std::size_t k; (k = fread(buf, 1, sizeof buf, f)) > 0;)
        text.append(buf, k);
    pclose(f);
    std::istringstream in(text);
    return read_column(in);
}

TEST(AllanStable32, GpsPhase) {
    const auto x = read_gps();
    if (x.empty())
        GTEST_SKIP() << "gzip not available to unpack the GPS reference record";
    ASSERT_EQ(x.size(), 241218u);
    check_table("gps_stable32_ADEV_decade.txt", x, 1.0, Estimator::Adev, true);
    check_table("gps_stable32_OADEV_octave.txt", x, 1.0, Estimator::Oadev, true);
    check_table("gps_stable32_MDEV_octave.txt", x, 1.0, Estimator::Mdev, true);
}

TEST(AllanTaus, SetsFollowStable32) {
    using eou::allan::TauSet;
    EXPECT_EQ(eou::allan::averaging_factors(TauSet::Octave, 1001),
              (std::vector<std::int64_t>{1, 2, 4, 8, 16, 32, 64, 128}));
    EXPECT_EQ(eou::allan::averaging_factors(TauSet::Decade, 241218).back(), 40000);
    EXPECT_EQ(eou::allan::averaging_factors(TauSet::All, 1001).size(), 250u);
    EXPECT_TRUE(eou::allan::averaging_factors(TauSet::Octave, 4).empty());
}

TEST(AllanChi2, QuantilesMatchTables) {
    // Abramowitz & Stegun Table 26.8 / any chi-square table, 4-5 digits.
    EXPECT_NEAR(eou::allan::chi2_quantile(0.95, 1), 3.841459, 1e-6);
    EXPECT_NEAR(eou::allan::chi2_quantile(0.05, 10), 3.940299, 1e-6);
    EXPECT_NEAR(eou::allan::chi2_quantile(0.975, 100), 129.5612, 1e-4);
    EXPECT_NEAR(eou::allan::chi2_quantile(0.5, 2), 2.0 * std::log(2.0), 1e-12);
}

// The 9-point NBS Monograph 140 frequency data set (892, 809, ..., 677), as published with its
// deviations in W. J. Riley, "The Calculation of Time Domain Frequency Stability" (Hamilton
// Technical Services; Table I) -- values not in the shared reference folder. Printed to 7
// significant digits: tolerance half a unit in the 7th digit.
TEST(AllanPublished, Nbs140NinePointSet) {
    const std::vector<double> y = {892, 809, 823, 798, 671, 644, 883, 903, 677};
    const auto x = eou::allan::rate_to_phase(y, 1.0);
    struct Case {
        Estimator e;
        std::int64_t m;
        double value, half_unit;
        std::int64_t terms;
    };
    const Case cases[] = {
        {Estimator::Adev, 1, 91.22945, 5e-6, 8},  {Estimator::Adev, 2, 115.8082, 5e-5, 3},
        {Estimator::Oadev, 1, 91.22945, 5e-6, 8}, {Estimator::Oadev, 2, 85.95287, 5e-6, 6},
        {Estimator::Mdev, 1, 91.22945, 5e-6, 8},  {Estimator::Mdev, 2, 74.78849, 5e-6, 5},
    };
    for (const Case &c : cases) {
        const auto p = eou::allan::deviation(x, 1.0, c.e, c.m);
        EXPECT_NEAR(p.deviation, c.value, c.half_unit)
            << eou::allan::estimator_name(c.e) << " m = " << c.m;
        EXPECT_EQ(p.terms, c.terms) << eou::allan::estimator_name(c.e) << " m = " << c.m;
    }
}

// ---- synthetic records against theory ----------------------------------------------------------

// White rate noise of known density N (deg/s * sqrt(s) = deg/sqrt(s)): the slope -1/2 fit read
// at 1 s must recover N within the 68.3 % chi-square interval of the tau = 1 s estimate
// (white FM, alpha = 0), SP 1065 Eq. 10 sigma^2(tau) = N^2 / tau.
TEST(AllanSynthetic, WhiteNoiseRecoversArwWithinConfidence) {
    const double rate = 128.0, n_density = 0.005; // deg/sqrt(s) = 0.3 deg/sqrt(hr)
    const std::size_t n = 1u << 20;
    std::mt19937_64 gen(20240601);
    std::normal_distribution<double> g(0.0, n_density * std::sqrt(rate));
    std::vector<double> y(n);
    for (double &v : y)
        v = 0.01 + g(gen);
    const auto x = eou::allan::rate_to_phase(y, 1.0 / rate);
    const auto factors = eou::allan::averaging_factors(eou::allan::TauSet::Octave,
                                                       static_cast<std::int64_t>(x.size()));
    const auto rows = eou::allan::analyse(x, 1.0 / rate, Estimator::Oadev, factors, 0);
    std::vector<eou::allan::Point> pts;
    const eou::allan::Row *at1 = nullptr;
    for (const auto &r : rows) {
        pts.push_back(r.point);
        if (r.point.m == 128)
            at1 = &r;
    }
    ASSERT_NE(at1, nullptr);
    const auto fit = eou::allan::fit_noise(pts, Estimator::Oadev);
    ASSERT_TRUE(fit.random_walk.has_value());
    const double lo = fit.random_walk->value * at1->chi2.lo / at1->point.deviation;
    const double hi = fit.random_walk->value * at1->chi2.hi / at1->point.deviation;
    EXPECT_LE(lo, n_density) << "fit " << fit.random_walk->value;
    EXPECT_GE(hi, n_density) << "fit " << fit.random_walk->value;
    EXPECT_LT(fit.random_walk->rms_residual, 0.05); // decades: the long-tau scatter (edf ~ 20)
    EXPECT_EQ(fit.random_walk->tau_min, 1.0 / rate);
    // Noise identification sees white FM at short tau.
    EXPECT_EQ(eou::allan::identify_noise(x, 1), 0);
    EXPECT_EQ(eou::allan::identify_noise(x, 16), 0);
}

// Allan variance of the sampled sum of white noise (variance sw^2 per sample) and a discrete
// first-order Gauss-Markov sequence b_{k+1} = phi b_k + w_k (stationary variance s^2,
// phi = exp(-dt / tc)), from the autocovariance: AVAR(m) = V(m) - C(m), V the variance of an
// m-sample mean, C the covariance of two adjacent means.
double gm_white_avar(double sw, double s, double phi, std::int64_t m) {
    const double md = static_cast<double>(m);
    double v = md, c = 0, p = 1;
    for (std::int64_t d = 1; d < 2 * m; ++d) {
        p *= phi;
        if (d < m)
            v += 2.0 * (md - static_cast<double>(d)) * p;
        c += static_cast<double>(std::min(d, 2 * m - d)) * p;
    }
    return sw * sw / md + s * s * (v - c) / (md * md);
}

// Gauss-Markov bias of known sigma and correlation time on top of white noise: the bias
// instability read from the flat minimum (sigma_min / 0.664) must be within 10 % of the same
// quantity on the theoretical curve at the same taus, and the tau of the minimum within one
// octave.
TEST(AllanSynthetic, GaussMarkovBiasInstabilityWithinTenPercent) {
    const double rate = 100.0, dt = 1.0 / rate;
    const double n_density = 0.002, s = 0.005, tc = 20.0; // deg/sqrt(s), deg/s, s
    const double sw = n_density * std::sqrt(rate), phi = std::exp(-dt / tc);
    const std::size_t n = 1u << 21;
    std::mt19937_64 gen(424242);
    std::normal_distribution<double> g(0.0, 1.0);
    std::vector<double> y(n);
    double b = s * g(gen);
    const double q = s * std::sqrt(1.0 - phi * phi);
    for (double &v : y) {
        v = sw * g(gen) + b;
        b = phi * b + q * g(gen);
    }
    const auto x = eou::allan::rate_to_phase(y, dt);
    const auto factors = eou::allan::averaging_factors(eou::allan::TauSet::Octave,
                                                       static_cast<std::int64_t>(x.size()));
    const auto pts = eou::allan::deviations(x, dt, Estimator::Oadev, factors);
    const auto fit = eou::allan::fit_noise(pts, Estimator::Oadev);
    ASSERT_TRUE(fit.bias_instability.has_value());
    // First local minimum of the theoretical curve at the same taus (as fit_noise reads it).
    double theory_min = 0, theory_tau = 0, prev = 1e300;
    for (const auto &p : pts) {
        if ((p.terms + 2 * p.m) / p.m - 2 < 10)
            continue; // fit_noise's default min_terms
        const double dev = std::sqrt(gm_white_avar(sw, s, phi, p.m));
        if (dev >= prev)
            break;
        theory_min = prev = dev;
        theory_tau = p.tau;
    }
    const double theory_b = theory_min / eou::allan::kFlickerFloorFactor;
    EXPECT_NEAR(*fit.bias_instability, theory_b, 0.10 * theory_b)
        << "tau at min " << *fit.tau_at_min << " s (theory " << theory_tau << " s)";
    EXPECT_GE(*fit.tau_at_min, theory_tau / 2.001);
    EXPECT_LE(*fit.tau_at_min, theory_tau * 2.001);
    // The white part still gives the ARW.
    ASSERT_TRUE(fit.random_walk.has_value());
    EXPECT_NEAR(fit.random_walk->value, n_density, 0.05 * n_density);
}

// ---- bad logs --------------------------------------------------------------------------------

std::vector<std::string> log_errors(const std::string &text, std::optional<double> rate = 100.0) {
    std::istringstream in(text);
    eou::io::SensorLogOptions opt;
    opt.rate_hz = rate;
    try {
        eou::io::read_sensor_log(in, "log.csv", opt);
    } catch (const eou::InputErrors &e) {
        std::vector<std::string> out;
        for (const auto &one : e.errors())
            out.push_back(one.what());
        return out;
    } catch (const eou::InputError &e) {
        return {e.what()};
    }
    return {};
}

TEST(AllanLog, NonMonotonicTime) {
    const auto e = log_errors("time_s,gz_dps\n0,1\n0.01,1\n0.005,1\n0.02,1\n");
    ASSERT_EQ(e.size(), 1u);
    EXPECT_EQ(e[0], "log.csv:4: column 'time_s': time 0.005 s is not after the previous row's "
                    "0.01 s; time must increase strictly");
}

TEST(AllanLog, GapIsAnError) {
    const auto e = log_errors("time_s,gz_dps\n0,1\n0.01,1\n0.02,1\n0.05,1\n0.06,1\n");
    ASSERT_EQ(e.size(), 1u);
    EXPECT_NE(
        e[0].find("log.csv:5: column 'time_s': step 0.03 from the previous row; expected 0.01 "
                  "(a gap: samples missing)"),
        std::string::npos)
        << e[0];
}

TEST(AllanLog, NanAndGarbageReportedWithColumns) {
    const auto e = log_errors("time_s,gz_dps,gx_dps\n0,1,2\n0.01,nan,2\n0.02,1,1..5\n");
    ASSERT_EQ(e.size(), 2u);
    EXPECT_EQ(e[0], "log.csv:3:6: column 'gz_dps': cannot parse \"nan\" as a finite number");
    EXPECT_EQ(e[1], "log.csv:4:8: column 'gx_dps': cannot parse \"1..5\" as a finite number");
}

TEST(AllanLog, RateMismatchAndMissingUnit) {
    auto e = log_errors("time_s,gz_dps\n0,1\n0.01,1\n0.02,1\n", 50.0);
    ASSERT_EQ(e.size(), 1u);
    EXPECT_NE(e[0].find("does not match the median time step 0.01 s"), std::string::npos) << e[0];
    e = log_errors("time_s,gz\n0,1\n0.01,1\n");
    ASSERT_EQ(e.size(), 1u);
    EXPECT_NE(e[0].find("log.csv:1:8: column 'gz': no unit in the name"), std::string::npos)
        << e[0];
    e = log_errors("gz_dps\n1\n2\n", std::nullopt);
    ASSERT_EQ(e.size(), 1u);
    EXPECT_NE(e[0].find("give --rate HZ"), std::string::npos) << e[0];
}

TEST(AllanLog, UnitsAndColumnsFromNames) {
    std::istringstream in("# c\nsample,gz_dps,ax_mps2,thz_deg\n0,1,2,3\n1,1,2,3\n2,1,2,3\n");
    eou::io::SensorLogOptions opt;
    opt.rate_hz = 10;
    opt.columns = {"gz", "thz_deg"};
    const auto log = eou::io::read_sensor_log(in, "x.csv", opt);
    ASSERT_EQ(log.columns.size(), 2u);
    EXPECT_EQ(log.columns[0].unit.label, "deg/s");
    EXPECT_EQ(log.columns[1].unit.quantity, eou::io::LogQuantity::Angle);
    EXPECT_EQ(log.rows, 3);
    EXPECT_DOUBLE_EQ(log.rate_hz, 10.0);
}

// ---- sensor log blocks: the same values and errors whatever the split ---------------------------
//
// The CSV rows are parsed in blocks cut at line ends, several blocks at a time on an executor
// (SensorLogOptions::for_each). A reading is written out as text (values as hex floats, or the
// error messages) and compared between one block and blocks of a few bytes run in reverse order,
// so every byte of the log is a block boundary in some split.

struct Split {
    std::size_t block_bytes;
    unsigned parallelism;
    bool reverse;
};
const Split kSplits[] = {{std::size_t{4} << 20, 1, false}, {1, 1, false},  {5, 2, true},
                         {16, 3, false},                   {64, 4, true},  {100, 7, true},
                         {std::size_t{1} << 19, 40, false}, {3, 40, true}};

std::string reading_of(eou::io::SensorLog log) {
    std::ostringstream out;
    out << std::hexfloat << "rows " << log.rows << ", rate " << log.rate_hz << ", time '"
        << log.time_column << "'\n";
    for (const auto &c : log.columns) {
        out << c.name << ":";
        for (double v : c.values)
            out << ' ' << v;
        out << '\n';
    }
    return out.str();
}

template <class Read> std::string reading_or_errors(Read read) {
    try {
        return reading_of(read());
    } catch (const eou::InputErrors &e) {
        std::string out;
        for (const auto &one : e.errors())
            out += std::string(one.what()) + "\n";
        return out;
    } catch (const eou::InputError &e) {
        return std::string(e.what()) + "\n";
    }
}

eou::io::SensorLogOptions split_options(const Split &s, std::optional<double> rate,
                                        std::vector<std::string> columns) {
    eou::io::SensorLogOptions opt;
    opt.rate_hz = rate;
    opt.columns = std::move(columns);
    opt.block_bytes = s.block_bytes;
    opt.parallelism = s.parallelism;
    if (s.reverse)
        opt.for_each = [](std::size_t n, const std::function<void(std::size_t)> &work) {
            for (std::size_t i = n; i-- > 0;)
                work(i);
        };
    return opt;
}

std::string read_split(const std::string &text, const Split &s, std::optional<double> rate = 100.0,
                       std::vector<std::string> columns = {}) {
    return reading_or_errors([&] {
        std::istringstream in(text);
        return eou::io::read_sensor_log(in, "log.csv", split_options(s, rate, columns));
    });
}

struct LogCase {
    const char *name;
    std::string text;
    std::optional<double> rate;
    std::vector<std::string> columns;
    std::string expect; // a part of the reading (a value or an error with its file:line:col)
};

std::vector<LogCase> log_cases() {
    return {
        {"blank lines, comments, quotes, CRLF",
         "# logger v2\r\ngz_dps\r\n0.5\r\n\r\n  # note\r\n\"-0.25\"\r\n \t1.0 \r\n\t\r\n2\r\n",
         100.0, {}, "gz_dps: 0x1p-1 -0x1p-2 0x1p+0 0x1p+1\n"},
        {"no newline at the end", "gz_dps\n1\n2\n3", 100.0, {}, "gz_dps: 0x1p+0 0x1p+1 0x1.8p+1\n"},
        {"bad value, CRLF", "gz_dps,gx_dps\r\n1,2\r\n3,4\r\n5, 1..5\r\n7,8\r\n", 100.0, {},
         "log.csv:4:4: column 'gx_dps': cannot parse \"1..5\" as a finite number\n"},
        {"bad value on the last line, no newline", "gz_dps\n1\n2\n3\nx", 100.0, {},
         "log.csv:5:1: column 'gz_dps': cannot parse \"x\" as a finite number\n"},
        {"missing field after comments",
         "time_s,gz_dps\n0,1\n# c\n0.01,2\n\n0.02\n0.03,4\n", std::nullopt, {},
         "log.csv:6: expected 2 fields, found 1\n"},
        {"quoted bad value", "time_s,gz_dps\n0,\"1\"\n0.01,\" nan\"\n0.02,3\n", std::nullopt, {},
         "log.csv:3:8: column 'gz_dps': cannot parse \"nan\" as a finite number\n"},
        {"time not increasing after blank lines",
         "t_ms;gz_dps\n0;1\n\n10;1\n\n\n5;1\n20;1\n", std::nullopt, {},
         "log.csv:7: column 't_ms': time 0.005 s is not after the previous row's 0.01 s"},
        {"gap after a comment", "time_s,gz_dps\n0,1\n0.01,1\n# pause\n0.05,1\n0.06,1\n0.07,1\n",
         std::nullopt, {}, "log.csv:5: column 'time_s': step 0.04 from the previous row"},
        {"selected columns, a skipped text field", "time_s,note,gz_dps,ax_mps2\n0,a,1,9.8\n"
         "0.01,\"b,c\",2,9.7\n0.02,d,3,9.9\n0.03,e,4,9.6\n", std::nullopt, {"ax_mps2", "gz"},
         "rows 4, rate 0x1.9p+6, time 'time_s'\nax_mps2: "},
        {"fields after the used ones are not read", "gz_dps,note\n1,\"x\n2,y,z\n3\n", 100.0,
         {"gz_dps"}, "gz_dps: 0x1p+0 0x1p+1 0x1.8p+1\n"},
        {"more than 20 bad rows: the first 20", [] {
             std::string t = "gz_dps\n";
             for (int i = 0; i < 60; ++i)
                 t += i % 2 ? "bad\n" : "1.5\n";
             return t;
         }(), 100.0, {}, "log.csv:41:1: column 'gz_dps': cannot parse \"bad\""},
        {"20 field-count errors, then rows read on", [] {
             std::string t = "time_s,gz_dps\n";
             for (int i = 0; i < 20; ++i)
                 t += "1\n";
             for (int i = 0; i < 30; ++i)
                 t += std::to_string(i) + (i == 25 ? ",oops\n" : ",1\n");
             return t;
         }(), std::nullopt, {}, "log.csv:21: expected 2 fields, found 1\n"},
        {"blank-looking lines", "gz_dps\n1\n \r\n\r\r\n\t \n2\n \r3\n4\n", 100.0, {},
         "gz_dps: 0x1p+0 0x1p+1 0x1p+2\n"},
        {"a header and no rows", "gz_dps\n# nothing\n", 100.0, {},
         "log.csv: the log has 0 data rows; need at least 2\n"},
    };
}

TEST(SensorLogBlocks, SameValuesAndErrorsForEverySplit) {
    for (const LogCase &c : log_cases()) {
        const std::string whole = read_split(c.text, kSplits[0], c.rate, c.columns);
        EXPECT_NE(whole.find(c.expect), std::string::npos) << c.name << ":\n" << whole;
        for (const Split &s : kSplits)
            EXPECT_EQ(read_split(c.text, s, c.rate, c.columns), whole)
                << c.name << ": blocks of " << s.block_bytes << " bytes, " << s.parallelism
                << " at a time" << (s.reverse ? ", in reverse order" : "");
    }
}

TEST(SensorLogBlocks, FileByPathReadsAsTheStream) {
    for (const LogCase &c : log_cases()) {
        const std::string path = scratch_dir() + "eou_sensor_log_blocks.csv";
        {
            std::ofstream f(path, std::ios::binary);
            f << c.text;
        }
        const std::string want = read_split(c.text, kSplits[0], c.rate, c.columns);
        for (const Split &s : kSplits) {
            const std::string got = reading_or_errors([&] {
                return eou::io::read_sensor_log(path, split_options(s, c.rate, c.columns));
            });
            // Messages name the file as given.
            std::string expected = want;
            for (std::size_t at; (at = expected.find("log.csv")) != std::string::npos;)
                expected.replace(at, 7, path);
            EXPECT_EQ(got, expected) << c.name << ": blocks of " << s.block_bytes;
        }
    }
}

// Every spelling of a number reads as the same double whether the row takes the fast path (a
// plain number) or the general one (the same number quoted), and as std::from_chars reads it.
TEST(SensorLogBlocks, PlainAndQuotedNumbersReadTheSame) {
    const std::vector<std::string> spellings = {
        "0", "-0", "0.5", "-0.012345678", "+2.25", "1.", "00012.5", "123456789012345678",
        "9007199254740992", "9007199254740993", "1234567890123456789", "12345678901234567890.5",
        "3.14159265358979323846", "0.1", "-0.30000000000000004", "1e-5", "-2.5E+3", "4.9e-324",
        "1.7976931348623157e308", "0.000000000000000000001", "99999999.99999999", "12345678.9"};
    std::vector<std::string> all = spellings;
    std::mt19937_64 gen(11);
    std::normal_distribution<double> g(0.0, 0.01);
    char buf[64];
    for (int i = 0; i < 3000; ++i) { // a logger's "%.9f" and longer fixed-point spellings
        std::snprintf(buf, sizeof buf, "%.*f", 6 + i % 13, g(gen) * (i % 7 == 0 ? 1e6 : 1.0));
        all.push_back(buf);
    }
    std::string plain = "gz_dps\n", quoted = "gz_dps\n";
    std::vector<double> want;
    for (const std::string &s : all) {
        plain += s + "\n";
        quoted += "\"" + s + "\"\n";
        double v = 0;
        const char *first = s.data() + (s[0] == '+' ? 1 : 0);
        const auto r = std::from_chars(first, s.data() + s.size(), v);
        ASSERT_TRUE(r.ec == std::errc() && r.ptr == s.data() + s.size()) << s;
        want.push_back(v);
    }
    for (const std::string *text : {&plain, &quoted}) {
        std::istringstream in(*text);
        eou::io::SensorLogOptions opt;
        opt.rate_hz = 1;
        const auto log = eou::io::read_sensor_log(in, "n.csv", opt);
        ASSERT_EQ(log.columns[0].values.size(), want.size());
        for (std::size_t i = 0; i < want.size(); ++i)
            EXPECT_EQ(std::memcmp(&log.columns[0].values[i], &want[i], sizeof(double)), 0)
                << all[i] << (text == &quoted ? " (quoted)" : "") << ": "
                << log.columns[0].values[i] << " vs " << want[i];
    }
}

// A line over the cap ends the reading with its own error at its line, as LineReader reports it,
// wherever the blocks are cut (the bad row before it is not reported, as before).
TEST(SensorLogBlocks, LineOverTheCapIsReportedAtItsLine) {
    std::string text = "gz_dps\n1\nbad\n2\n";
    text += std::string(eou::io::kMaxLineBytes + 1, '7') + "\n3\n";
    for (const Split &s : {Split{std::size_t{4} << 20, 1, false}, Split{std::size_t{1} << 20, 3, true},
                           Split{std::size_t{8} << 20, 2, false}})
        EXPECT_EQ(read_split(text, s),
                  "log.csv:5:1: line is longer than 16777216 bytes; expected a text file with one "
                  "record per line\n")
            << s.block_bytes;
}

// ---- CLI -------------------------------------------------------------------------------------

int run_eou(const std::string &args, std::string *out = nullptr) {
    const std::string tmp = scratch_dir() + "eou_allan_out.txt";
    const int rc =
        std::system((std::string(EOU_BINARY) + " " + args + " > " + tmp + " 2>&1").c_str());
    if (out) {
        std::ifstream f(tmp);
        std::stringstream ss;
        ss << f.rdbuf();
        *out = ss.str();
    }
    return WEXITSTATUS(rc);
}

std::string write_white_log(std::size_t n, double rate, double sw, unsigned seed) {
    const std::string path = scratch_dir() + "eou_allan_log_" + std::to_string(n) + ".csv";
    std::ofstream f(path);
    std::mt19937_64 gen(seed);
    std::normal_distribution<double> g(0.0, sw);
    f << "time_s,gz_dps,ax_mps2\n";
    char buf[128];
    for (std::size_t i = 0; i < n; ++i) {
        std::snprintf(buf, sizeof buf, "%.4f,%.8e,%.8e\n", static_cast<double>(i) / rate, g(gen),
                      9.81 + 0.01 * g(gen) / sw);
        f << buf;
    }
    return path;
}

TEST(AllanCli, TableFitsDatasheetAndPlot) {
    const double rate = 100, n_density = 0.01; // deg/sqrt(s) -> 0.6 deg/sqrt(hr)
    const std::string log = write_white_log(200000, rate, n_density * std::sqrt(rate), 99);
    const std::string ds = scratch_dir() + "eou_allan_ds.yaml";
    const std::string svg = scratch_dir() + "eou_allan.svg";
    std::remove(ds.c_str());
    std::remove(svg.c_str());
    std::string out;
    ASSERT_EQ(run_eou("allan --input " + log +
                          " --column gz --column ax --rate 100 --emit-datasheet " + ds +
                          " --plot " + svg + " --sensor-name synth",
                      &out),
              0)
        << out;
    EXPECT_NE(out.find("axis,m,tau_s,deviation,unit,terms,alpha,edf,ci_lo,ci_hi,v30_lo,v30_hi"),
              std::string::npos)
        << out;
    EXPECT_NE(out.find("gz_dps,1,0.01,"), std::string::npos);
    EXPECT_NE(out.find("# gz: angle_random_walk = "), std::string::npos) << out;
    std::ifstream f(ds);
    std::stringstream ss;
    ss << f.rdbuf();
    const std::string y = ss.str();
    EXPECT_EQ(y.rfind("datasheet_format: 1\nsensor: {name: \"synth\", source: \"eou allan on ", 0),
              0u)
        << y;
    const auto pos = y.find("angle_random_walk: {value: ");
    ASSERT_NE(pos, std::string::npos) << y;
    const double arw = std::stod(y.substr(pos + 27));
    EXPECT_NEAR(arw, n_density * 60, 0.05 * n_density * 60) << y; // deg/sqrt(hr)
    EXPECT_NE(y.find("unit: deg/sqrt(hr)}"), std::string::npos);
    // The accelerometer's white noise needs the tool's stop time to become a term, so it is
    // kept as a measured comment; the file goes through from-datasheet as written.
    EXPECT_NE(y.find("# measured accelerometer velocity_random_walk = "), std::string::npos) << y;
    EXPECT_EQ(y.find("velocity_random_walk: {value: "), std::string::npos) << y;
    std::string conv;
    EXPECT_EQ(run_eou("model from-datasheet " + ds + " --output -", &conv), 0) << conv;
    EXPECT_NE(conv.find("GXYZ-GRW"), std::string::npos) << conv;
    std::ifstream p(svg);
    std::stringstream ps;
    ps << p.rdbuf();
    EXPECT_EQ(ps.str().rfind("<svg ", 0), 0u);
    EXPECT_NE(ps.str().find("tau (s)"), std::string::npos);
}

TEST(AllanCli, TooShortForRequestedTauLeavesNoFiles) {
    const std::string log = write_white_log(50, 100, 0.1, 5);
    const std::string ds = scratch_dir() + "eou_allan_short.yaml";
    std::remove(ds.c_str());
    std::string out;
    EXPECT_EQ(run_eou("allan --input " + log + " --taus 1,2,30 --emit-datasheet " + ds, &out), 2);
    EXPECT_NE(
        out.find("eou: error: --taus: averaging factor 30 is too long for oadev of a log with "
                 "50 samples (needs at least 60)"),
        std::string::npos)
        << out;
    std::ifstream f(ds);
    EXPECT_FALSE(f.good()) << "datasheet left behind";
    EXPECT_EQ(run_eou("allan --input " + log + " --taus 1,x", &out), 2);
    const std::string tiny = scratch_dir() + "eou_allan_tiny.csv";
    std::ofstream(tiny) << "time_s,gz_dps\n0,1\n0.1,2\n0.2,1\n";
    EXPECT_EQ(run_eou("allan --input " + tiny, &out), 2);
    EXPECT_NE(out.find("too few for an Allan deviation"), std::string::npos) << out;
}

// ---- binary input, jobs, option validation -------------------------------------------------------

// The table without the "# input:" comment (it names the file and how it was read).
std::string without_input_line(const std::string &table) {
    std::istringstream in(table);
    std::string out;
    for (std::string line; std::getline(in, line);)
        if (line.rfind("# input: ", 0) != 0)
            out += line + "\n";
    return out;
}

template <class T> void append_le(std::string &bin, T v) {
    char b[sizeof(T)];
    std::memcpy(b, &v, sizeof v); // the test machine is little-endian (x86-64, aarch64)
    bin.append(b, sizeof b);
}

// Two channels of n samples as CSV (shortest round-trip text) and as interleaved binary of
// type T; the CSV values are exactly the doubles the binary decodes to (raw * scale).
template <class T>
void write_pair(std::size_t n, double scale, const std::string &csv, const std::string &bin) {
    std::mt19937_64 gen(17);
    std::normal_distribution<double> g(0.0, 1.0);
    std::string text = "gz_dps,ax_mps2\n", raw;
    char buf[64];
    for (std::size_t i = 0; i < n; ++i) {
        for (int ch = 0; ch < 2; ++ch) {
            const double x = (ch == 0 ? 0.05 : 0.002) * g(gen) + (ch == 0 ? 0.0 : 9.81);
            T r;
            if constexpr (std::is_integral_v<T>)
                r = static_cast<T>(std::lround(x / scale));
            else
                r = static_cast<T>(x / scale);
            append_le(raw, r);
            const double v = static_cast<double>(r) * scale;
            const auto res = std::to_chars(buf, buf + sizeof buf, v);
            text.append(buf, res.ptr);
            text += ch == 0 ? ',' : '\n';
        }
    }
    eou::test::write_file(csv, text);
    eou::test::write_file(bin, raw);
}

template <class T> void expect_binary_equals_csv(const std::string &dtype, double scale) {
    const std::string csv = scratch_dir() + "eou_allan_pair_" + dtype + ".csv";
    const std::string bin = scratch_dir() + "eou_allan_pair_" + dtype + ".bin";
    write_pair<T>(30000, scale, csv, bin);
    const std::string sc = scale == 1.0 ? "" : " --scale " + std::string([&] {
        char b[64];
        return std::string(b, std::to_chars(b, b + sizeof b, scale).ptr);
    }());
    std::string a, b;
    ASSERT_EQ(run_eou("allan --input " + csv + " --rate 200", &a), 0) << a;
    ASSERT_EQ(run_eou("allan --input " + bin + " --dtype " + dtype + sc +
                          " --column gz_dps --column ax_mps2 --rate 200",
                      &b),
              0)
        << b;
    EXPECT_NE(a.find("# gz: angle_random_walk"), std::string::npos) << a;
    EXPECT_EQ(without_input_line(a), without_input_line(b)) << dtype;
    EXPECT_NE(b.find("# input: " + bin + " (30000 samples at 200 Hz, rate given)"),
              std::string::npos)
        << b;
}

TEST(AllanBinary, Float64SameOutputAsCsv) { expect_binary_equals_csv<double>("f64", 1.0); }
TEST(AllanBinary, Float32SameOutputAsCsv) { expect_binary_equals_csv<float>("f32", 1.0); }
TEST(AllanBinary, Int16ScaledSameOutputAsCsv) {
    expect_binary_equals_csv<std::int16_t>("i16", 1.0 / 4096);
}
TEST(AllanBinary, Int32ScaledSameOutputAsCsv) {
    expect_binary_equals_csv<std::int32_t>("i32", 1e-7);
}

TEST(AllanBinary, BadFilesAreErrors) {
    const std::string bin = scratch_dir() + "eou_allan_bad.bin";
    eou::test::write_file(bin, std::string(20, '\0'));
    std::string out;
    EXPECT_EQ(run_eou("allan --input " + bin + " --dtype f64 --column gz_dps --column gx_dps "
                      "--rate 100",
                      &out),
              2);
    EXPECT_NE(out.find(bin + ": file size 20 bytes is not a whole number of 16-byte frames (2 "
                             "channel(s) of 8-byte samples)"),
              std::string::npos)
        << out;
    EXPECT_EQ(run_eou("allan --input " + bin + " --dtype f32 --column gz --rate 100", &out), 2);
    EXPECT_NE(out.find("channel 'gz': no unit in the name"), std::string::npos) << out;
    EXPECT_EQ(run_eou("allan --input " + bin + " --dtype f32 --column gz_dps", &out), 2);
    EXPECT_NE(out.find("give --rate HZ"), std::string::npos) << out;
    EXPECT_EQ(run_eou("allan --input " + bin + " --dtype f16 --column gz_dps --rate 1", &out), 2);
    std::string nan;
    for (int i = 0; i < 10; ++i)
        append_le(nan, i == 7 ? std::numeric_limits<float>::quiet_NaN() : 1.0f);
    eou::test::write_file(bin, nan);
    EXPECT_EQ(run_eou("allan --input " + bin + " --dtype f32 --column gz_dps --rate 1", &out), 2);
    EXPECT_NE(out.find("frame 7 (byte offset 28), channel 'gz_dps': the sample is not a finite "
                       "number"),
              std::string::npos)
        << out;
    EXPECT_EQ(run_eou("allan --input " + bin + " --scale 2 --rate 1", &out), 2);
    EXPECT_NE(out.find("--scale applies to binary input"), std::string::npos) << out;
}

// A log of several 8 MiB windows, two channels interleaved, read in order and through a
// concurrent executor: the same values; with non-finite samples in two later windows, the error
// names the first of them whatever order the windows were decoded in.
TEST(AllanBinary, WindowsInParallelGiveTheSameValuesAndFirstError) {
    const std::string bin = scratch_dir() + "eou_allan_windows.bin";
    constexpr std::size_t kFrames = 2'600'000; // 2 x 4 bytes x 2.6M = 20.8 MB: 3 windows
    std::string raw;
    raw.reserve(kFrames * 8);
    std::mt19937 gen(7);
    std::uniform_int_distribution<std::int32_t> d(-100000, 100000);
    std::vector<double> gz, gx;
    for (std::size_t i = 0; i < kFrames; ++i) {
        const std::int32_t a = d(gen), b = d(gen);
        append_le(raw, a);
        append_le(raw, b);
        gz.push_back(static_cast<double>(a) * 1e-4);
        gx.push_back(static_cast<double>(b) * 1e-4);
    }
    eou::test::write_file(bin, raw);
    eou::io::BinaryLogOptions o;
    o.type = eou::io::BinaryType::Int32;
    o.channels = {"gz_dps", "gx_dps"};
    o.scale = 1e-4;
    o.rate_hz = 100;
    const auto in_order = eou::io::read_binary_log(bin, o);
    // Reversed order: the last window first.
    o.for_each = [](std::size_t n, const std::function<void(std::size_t)> &work) {
        for (std::size_t i = n; i-- > 0;)
            work(i);
    };
    const auto reversed = eou::io::read_binary_log(bin, o);
    ASSERT_EQ(in_order.rows, static_cast<std::int64_t>(kFrames));
    ASSERT_EQ(reversed.rows, static_cast<std::int64_t>(kFrames));
    EXPECT_EQ(in_order.columns[0].values, gz);
    EXPECT_EQ(in_order.columns[1].values, gx);
    EXPECT_EQ(reversed.columns[0].values, gz);
    EXPECT_EQ(reversed.columns[1].values, gx);

    const float nan = std::numeric_limits<float>::quiet_NaN();
    std::string fraw;
    for (std::size_t i = 0; i < kFrames; ++i) {
        append_le(fraw, i == 1'500'000 ? 1.0f : 0.5f);
        append_le(fraw, i == 1'500'000 || i == 2'500'000 ? nan : 0.25f);
    }
    eou::test::write_file(bin, fraw);
    o.type = eou::io::BinaryType::Float32;
    o.scale = 1;
    try {
        (void)eou::io::read_binary_log(bin, o);
        ADD_FAILURE() << "a NaN sample was accepted";
    } catch (const eou::InputError &e) {
        EXPECT_NE(std::string(e.what()).find("frame 1500000 (byte offset 12000004), channel "
                                             "'gx_dps': the sample is not a finite number"),
                  std::string::npos)
            << e.what();
    }
    std::remove(bin.c_str());
}

TEST(AllanCli, JobsGiveTheSameOutput) {
    const std::string log = write_white_log(40000, 100, 0.05, 3);
    std::string one, two, three;
    ASSERT_EQ(run_eou("allan --input " + log, &one), 0) << one;
    ASSERT_EQ(run_eou("allan --input " + log + " --jobs 2", &two), 0) << two;
    ASSERT_EQ(run_eou("allan --input " + log + " --jobs 3 --column gz", &three), 0) << three;
    EXPECT_EQ(one, two);
    std::string single;
    ASSERT_EQ(run_eou("allan --input " + log + " --column gz", &single), 0) << single;
    EXPECT_EQ(single, three);
}

// A log of ~9.5 MB (several rounds of 512 KiB blocks for any --jobs) with bad rows and odd lines
// just before and after the 4 MiB and 8 MiB offsets: the same messages for every --jobs, and
// the same table once the bad rows are taken out.
TEST(AllanCli, JobsGiveTheSameErrorsAcrossBlocks) {
    const std::string path = scratch_dir() + "eou_allan_blocks.csv";
    std::mt19937_64 gen(17);
    std::normal_distribution<double> g(0.0, 0.01);
    std::vector<std::string> lines = {"# gyro log", "gz_dps"};
    char buf[64];
    std::size_t bytes = 14;
    std::vector<std::size_t> bad_lines;
    std::vector<std::string> bad_rows;
    const std::size_t near[] = {std::size_t{4} << 20, std::size_t{8} << 20};
    std::size_t next_near = 0;
    while (bytes < (std::size_t{19} << 19)) { // 9.5 MiB
        std::snprintf(buf, sizeof buf, "%.9f", g(gen));
        std::string row = buf;
        if (next_near < 2 && bytes + 40 > near[next_near]) {
            static const char *odd[] = {"1..5", "\"0.5\"", "", "# c", "nan", " 2.5\r", "x"};
            for (const char *o : odd) {
                lines.push_back(o);
                bytes += std::strlen(o) + 1;
                if (std::string(o) == "1..5" || std::string(o) == "nan" || std::string(o) == "x") {
                    bad_lines.push_back(lines.size());
                    bad_rows.push_back(o);
                }
            }
            ++next_near;
        }
        lines.push_back(row);
        bytes += row.size() + 1;
    }
    {
        std::ofstream f(path, std::ios::binary);
        for (const std::string &l : lines)
            f << l << '\n';
    }
    std::string want;
    for (std::size_t k = 0; k < bad_lines.size(); ++k)
        want += "eou: error: " + path + ":" + std::to_string(bad_lines[k]) +
                ":1: column 'gz_dps': cannot parse \"" + bad_rows[k] + "\" as a finite number\n";
    ASSERT_EQ(bad_lines.size(), 6u);
    std::string out;
    for (const char *jobs : {"1", "2", "3"}) {
        EXPECT_EQ(run_eou("allan --input " + path + " --rate 100 --jobs " + jobs, &out), 2);
        EXPECT_EQ(out, want) << "--jobs " << jobs;
    }
    // Without the bad rows: one table for every --jobs.
    {
        std::ofstream f(path, std::ios::binary);
        for (std::size_t i = 0; i < lines.size(); ++i)
            if (std::find(bad_lines.begin(), bad_lines.end(), i + 1) == bad_lines.end())
                f << lines[i] << '\n';
    }
    std::string one, other;
    ASSERT_EQ(run_eou("allan --input " + path + " --rate 100 --jobs 1 --taus 1,2,3", &one), 0)
        << one;
    EXPECT_NE(one.find(" samples at 100 Hz"), std::string::npos) << one;
    for (const char *jobs : {"2", "3"}) {
        ASSERT_EQ(
            run_eou("allan --input " + path + " --rate 100 --jobs " + jobs + " --taus 1,2,3", &other),
            0)
            << other;
        EXPECT_EQ(other, one) << "--jobs " << jobs;
    }
}

TEST(AllanCli, HugeIntegerOptionsAreErrorsNotCrashes) {
    const std::string log = write_white_log(50, 100, 0.1, 5);
    std::string out;
    EXPECT_EQ(run_eou("allan --input " + log + " --taus 6148914691236517206", &out), 2);
    EXPECT_NE(out.find("eou: error: --taus: averaging factor 6148914691236517206 is too long for "
                       "oadev of a log with 50 samples (needs at least 12297829382473034412)"),
              std::string::npos)
        << out;
    EXPECT_EQ(run_eou("allan --input " + log + " --type mdev --taus 9223372036854775807", &out),
              2);
    EXPECT_NE(out.find("(needs at least 27670116110564327421)"), std::string::npos) << out;
    EXPECT_EQ(run_eou("allan --input " + log + " --taus 99999999999999999999", &out), 2);
    EXPECT_NE(out.find("is not an averaging factor"), std::string::npos) << out;
    EXPECT_EQ(run_eou("allan --input " + log + " --jobs 0", &out), 2);
    EXPECT_NE(out.find("--jobs: jobs = 0; must be in [1, 256]"), std::string::npos) << out;
    EXPECT_EQ(run_eou("allan --input " + log + " --jobs 9223372036854775807", &out), 2);
    EXPECT_EQ(run_eou("allan --input " + log + " --min-terms -1", &out), 2);
    EXPECT_NE(out.find("--min-terms: min-terms = -1; must be >= 0"), std::string::npos) << out;
}

TEST(AllanLib, DatasheetFiguresConvertUnits) {
    eou::allan::NoiseParameters fit;
    fit.random_walk = eou::allan::SlopeFit{0.01, -0.5, 1, 0, 0, 0, 0}; // deg/s*sqrt(s)
    fit.bias_instability = 1e-3;                                      // deg/s
    fit.rate_random_walk = eou::allan::SlopeFit{2e-4, 0.5, 3, 0, 0, 0, 0};
    const double deg = 3.14159265358979323846 / 180;
    const auto g = eou::allan::datasheet_figures(fit, deg, true);
    EXPECT_NEAR(*g.random_walk, 0.6, 1e-12);          // deg/sqrt(hr)
    EXPECT_NEAR(*g.random_walk_per_hz, 0.01, 1e-14);  // deg/s/sqrt(Hz)
    EXPECT_NEAR(*g.bias_instability, 3.6, 1e-12);     // deg/hr
    EXPECT_NEAR(*g.rate_random_walk, 43.2, 1e-10);    // deg/hr/sqrt(hr)
    const auto a = eou::allan::datasheet_figures(fit, 9.80665e-3, false); // data in mg
    EXPECT_NEAR(*a.random_walk, 0.01 * 9.80665e-3 * 60, 1e-15); // m/s/sqrt(hr)
    EXPECT_NEAR(*a.bias_instability, 1e-3, 1e-15);              // mg
    EXPECT_NEAR(*a.rate_random_walk, 2e-4 * 9.80665e-3, 1e-18);
    EXPECT_FALSE(eou::allan::datasheet_figures({}, 1, true).random_walk.has_value());
}

// Phase records of every noise type for the lag-1 tests: white phase, white rate (random-walk
// phase), random-walk rate (integrated twice), their sum with the white phase scaled by
// `white`, and random-walk phase with an offset of 10^6 and a constant rate (which the shift
// and the fitted line must absorb): every alpha from 2 to -2 and every differencing depth.
std::vector<std::vector<double>> noise_records(std::size_t n, std::uint64_t seed, double white) {
    std::mt19937_64 gen(seed);
    std::normal_distribution<double> g(0.0, 1.0);
    std::vector<std::vector<double>> records(5, std::vector<double>(n));
    double x1 = 0, x2 = 0, v2 = 0;
    for (std::size_t i = 0; i < n; ++i) {
        records[0][i] = g(gen);
        x1 += g(gen);
        records[1][i] = x1;
        v2 += g(gen);
        x2 += v2;
        records[2][i] = x2;
        records[3][i] = records[0][i] * white + x1 + 1e-3 * x2;
        records[4][i] = 1e6 + 25.0 * static_cast<double>(i) + x1;
    }
    return records;
}

TEST(AllanLib, FusedNoiseIdentificationEqualsOnePassPerFactor) {
    // 100003 points: not a multiple of the block or of the factors.
    const auto records = noise_records(100003, 4242, 50);
    std::vector<std::int64_t> factors;
    for (std::int64_t m = 1; m <= 4000; m = m < 10 ? m + 1 : m * 3 / 2)
        factors.push_back(m);
    factors.push_back(1 << 15);
    factors.push_back(1 << 15 | 1);
    int seen[5] = {0, 0, 0, 0, 0};
    for (const auto &x : records) {
        const auto all = eou::allan::identify_noise_all(x, factors);
        ASSERT_EQ(all.size(), factors.size());
        for (std::size_t k = 0; k < factors.size(); ++k) {
            const auto one = eou::allan::identify_noise(x, factors[k]);
            ASSERT_EQ(all[k], one) << "m = " << factors[k];
            if (one)
                ++seen[*one + 2];
        }
    }
    for (int a = 0; a < 5; ++a)
        EXPECT_GT(seen[a], 0) << "alpha " << a - 2 << " never identified: the test covers less";
}

// The textbook form of the lag-1 test (SP 1065 §5.6; Riley & Greenhall 2004), with stored series:
// decimate, remove the fitted line, then per d: difference, subtract the mean, r1 from two passes.
std::optional<int> staged_noise_id(const std::vector<double> &x, std::int64_t m) {
    const auto n = static_cast<std::int64_t>(x.size());
    if (n / m < 30)
        return std::nullopt;
    std::vector<double> z;
    for (std::int64_t i = 0; i < n; i += m)
        z.push_back(x[static_cast<std::size_t>(i)]);
    const double nz = static_cast<double>(z.size());
    double st = 0, sz = 0, stt = 0, stz = 0;
    for (std::size_t j = 0; j < z.size(); ++j) {
        const double t = static_cast<double>(j);
        st += t, sz += z[j], stt += t * t, stz += t * z[j];
    }
    const double b = (nz * stz - st * sz) / (nz * stt - st * st), a = (sz - b * st) / nz;
    for (std::size_t j = 0; j < z.size(); ++j)
        z[j] -= a + b * static_cast<double>(j);
    for (int d = 0;; ++d) {
        double mean = 0;
        for (double v : z)
            mean += v;
        mean /= static_cast<double>(z.size());
        double num = 0, den = 0;
        for (std::size_t i = 0; i < z.size(); ++i) {
            den += (z[i] - mean) * (z[i] - mean);
            if (i > 0)
                num += (z[i - 1] - mean) * (z[i] - mean);
        }
        const double r1 = den > 0 ? num / den : 0.0, delta = r1 / (1 + r1);
        if (delta < 0.25 || d >= 2)
            return std::clamp(static_cast<int>(-std::lround(2 * delta)) - 2 * d + 2, -2, 2);
        for (std::size_t i = 0; i + 1 < z.size(); ++i)
            z[i] = z[i + 1] - z[i];
        z.pop_back();
        if (z.size() < 3)
            return std::nullopt;
    }
}

TEST(AllanLib, OnePassNoiseIdentificationEqualsTheStagedTest) {
    // The one-pass sums (shifted raw moments for d = 0, 1, 2 at once) against the stored, staged
    // computation: the same alpha at every factor, on records of every noise type, with a large
    // offset and drift added (which the shift and the fitted line must absorb).
    // Both the one-factor form and the fused sweep (its vector lanes) are compared.
    const auto records = noise_records(60001, 99, 30);
    std::vector<std::int64_t> factors;
    for (std::int64_t m = 1; m <= 2000; m = m < 8 ? m + 1 : m * 5 / 4)
        factors.push_back(m);
    int compared = 0, seen[5] = {0, 0, 0, 0, 0};
    for (const auto &x : records) {
        const auto fused = eou::allan::identify_noise_all(x, factors);
        for (std::size_t k = 0; k < factors.size(); ++k) {
            const auto want = staged_noise_id(x, factors[k]);
            ASSERT_EQ(eou::allan::identify_noise(x, factors[k]), want) << "m = " << factors[k];
            ASSERT_EQ(fused[k], want) << "fused, m = " << factors[k];
            ++compared;
            if (want)
                ++seen[*want + 2];
        }
    }
    EXPECT_GT(compared, 150);
    for (int a = 0; a < 5; ++a)
        EXPECT_GT(seen[a], 0) << "alpha " << a - 2 << " never identified: the test covers less";
}

} // namespace
