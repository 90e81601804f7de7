// Survey programs (docs/survey-program.md): legs of one well propagated as R per station, S per
// leg, W and G per well (docs/error-model.md §1.5, §2.5).
//
// Checks, all against something computed independently of the leg machinery:
// - a one-leg program is bit-identical to the plain one-model run;
// - two legs of the same model reproduce the single-leg R, W and G terms (the sources are the
//   same) and reset S: C_S = (v - v2)(v - v2)ᵀ + v2 v2ᵀ, with v the single-leg vector and v2 the
//   vector of a one-model run whose tie-on is the last station of leg 1;
// - a Monte Carlo of the error sources themselves (the measurements perturbed, positions by the
//   balanced-tangential sum whose derivatives the engine uses) matches the analytic covariance
//   within its sampling error at a station of each of three legs;
// - streaming (chunks) and in-memory runs of a program give the same bits;
// - bad programs are refused with the leg and line.
#include "test_util.hpp"

#include "eou/error.hpp"
#include "eou/io/compass_ipm.hpp"
#include "eou/io/program_yaml.hpp"
#include "eou/io/survey_csv.hpp"
#include "eou/io/table.hpp"
#include "eou/run.hpp"
#include "eou/sidetrack.hpp"
#include "eou/units.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstring>
#include <iostream>
#include <limits>
#include <random>
#include <sstream>

namespace {

using eou::test::source_path;
constexpr double kDeg = eou::units::kDeg;
constexpr double kInf = std::numeric_limits<double>::infinity();

eou::Survey read_survey(const std::string &rel) {
    return eou::io::read_survey_csv_file(source_path(rel), std::cin).survey;
}

eou::ToolModel model(const std::string &rel) { return eou::io::load_model_file(source_path(rel)); }

eou::WellTools program(std::vector<std::pair<const eou::ToolModel *, double>> legs) {
    eou::WellTools t;
    t.program = true;
    for (auto &[m, to] : legs) t.legs.push_back({m, to, "", {}});
    return t;
}

bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

std::array<double, 6> arr(const eou::Cov6 &c) { return {c.nn, c.ee, c.vv, c.ne, c.nv, c.ev}; }

// Per-term covariances and vectors at every station of a run, by source.
struct PerTerm {
    std::vector<std::string> code;
    std::vector<std::size_t> leg;
    std::vector<std::vector<std::array<double, 6>>> cov; // [source][station]
    std::vector<std::vector<std::array<double, 3>>> vec; // [source][station], when has_vec
    std::vector<bool> has_vec;
    std::vector<eou::Cov6> total;
};

PerTerm per_term(const eou::WellTools &tools, const eou::Survey &s) {
    eou::RunSettings rs;
    rs.propagation.per_term = true;
    rs.propagation.term_vectors = true;
    eou::WellRun run(tools, s, rs);
    PerTerm p;
    for (std::size_t t = 0; t < run.terms().size(); ++t) {
        p.code.push_back(run.terms()[t]->code);
        p.leg.push_back(run.term_leg(t));
        p.has_vec.push_back(run.has_term_vector(t));
    }
    p.cov.resize(p.code.size());
    p.vec.resize(p.code.size());
    eou::WellRun::Block b;
    while (run.next(b)) {
        for (std::size_t j = 0; j < b.rows.size(); ++j) {
            p.total.push_back(b.rows[j].cov);
            for (std::size_t t = 0; t < p.code.size(); ++t) {
                std::array<double, 6> c;
                for (int k = 0; k < 6; ++k) c[k] = b.raw.per_term[t][k][j];
                p.cov[t].push_back(c);
                std::array<double, 3> v{0, 0, 0};
                if (p.has_vec[t] && b.raw.term_vector[t][0])
                    for (int k = 0; k < 3; ++k) v[k] = b.raw.term_vector[t][k][j];
                p.vec[t].push_back(v);
            }
        }
    }
    return p;
}

void expect_close(const std::array<double, 6> &a, const std::array<double, 6> &b, double rel,
                  const std::string &what) {
    double scale = 0;
    for (int k = 0; k < 3; ++k) scale = std::max(scale, std::fabs(b[k]));
    for (int k = 0; k < 6; ++k)
        EXPECT_NEAR(a[k], b[k], rel * scale + 1e-300) << what << " component " << k;
}

TEST(SurveyProgram, OneLegProgramIsBitIdenticalToTheOneModelRun) {
    const auto m = model("models/iscwsa-mwd-rev5.yaml");
    const auto s = read_survey("surveys/iscwsa-1.csv");
    eou::RunSettings rs;
    const auto plain = eou::run_well(eou::WellTools(m), s, rs);
    const auto prog = eou::run_well(program({{&m, kInf}}), s, rs);
    ASSERT_EQ(plain.rows.size(), prog.rows.size());
    for (std::size_t k = 0; k < plain.rows.size(); ++k) {
        const auto a = arr(plain.rows[k].cov), b = arr(prog.rows[k].cov);
        for (int c = 0; c < 6; ++c) ASSERT_TRUE(same_bits(a[c], b[c])) << "station " << k;
        EXPECT_EQ(prog.rows[k].leg, 0u);
    }
}

// ISCWSA well #1 with Rev 5 split at MD 2400 m (inclined, inside the build): leg 2's tie-on is
// the station at 2400 m.
TEST(SurveyProgram, TwoLegsOfOneModelKeepRWGAndResetS) {
    const auto m = model("models/iscwsa-mwd-rev5.yaml");
    const auto s = read_survey("surveys/iscwsa-1.csv");
    std::size_t split = 0;
    while (s.md[split] < 2400.0) ++split;
    ASSERT_DOUBLE_EQ(s.md[split], 2400.0);
    const PerTerm one = per_term(eou::WellTools(m), s);
    const PerTerm two = per_term(program({{&m, 2400.0}, {&m, kInf}}), s);
    // The run of leg 2's stations alone, tied on at 2400 m with its TVD (same Jacobians below).
    eou::Survey sub;
    sub.source = s.source;
    sub.params = s.params;
    sub.azimuth_reference = s.azimuth_reference;
    {
        eou::RunSettings rs;
        const auto full = eou::run_well(eou::WellTools(m), s, rs);
        for (std::size_t k = split; k < s.size(); ++k) {
            sub.md.push_back(s.md[k]);
            sub.inc.push_back(s.inc[k]);
            sub.azi.push_back(s.azi[k]);
            sub.tvd.push_back(full.rows[k].tvd);
        }
    }
    const PerTerm tail = per_term(eou::WellTools(m), sub);

    const std::size_t n = s.size();
    ASSERT_EQ(two.total.size(), n);
    std::size_t checked_s = 0;
    for (std::size_t t = 0; t < one.code.size(); ++t) {
        const std::string &code = one.code[t];
        const auto prop = m.terms[t].propagation;
        // Sources of this code in the two-leg run.
        std::vector<std::size_t> src;
        for (std::size_t u = 0; u < two.code.size(); ++u)
            if (two.code[u] == code) src.push_back(u);
        for (std::size_t k : {split - 10, split, split + 1, split + 25, n - 1}) {
            std::array<double, 6> sum{};
            for (std::size_t u : src)
                for (int c = 0; c < 6; ++c) sum[c] += two.cov[u][k][c];
            if (prop == eou::Propagation::Systematic && k > split) {
                // (v - v2)(v - v2)ᵀ + v2 v2ᵀ
                const auto &v = one.vec[t][k];
                const auto &v2 = tail.vec[t][k - split];
                const double a[3] = {v[0] - v2[0], v[1] - v2[1], v[2] - v2[2]};
                const std::array<double, 6> want = {
                    a[0] * a[0] + v2[0] * v2[0], a[1] * a[1] + v2[1] * v2[1],
                    a[2] * a[2] + v2[2] * v2[2], a[0] * a[1] + v2[0] * v2[1],
                    a[0] * a[2] + v2[0] * v2[2], a[1] * a[2] + v2[1] * v2[2]};
                expect_close(sum, want, 1e-9, code + " (S reset) at station " + std::to_string(k));
                ++checked_s;
            } else {
                expect_close(sum, one.cov[t][k], 1e-12, code + " at station " + std::to_string(k));
            }
            if (prop == eou::Propagation::Well || prop == eou::Propagation::Global) {
                EXPECT_EQ(src.size(), 1u) << code << ": one source per well";
            }
        }
    }
    EXPECT_GT(checked_s, 20u);
    // The S reset makes a difference here (else the check above proves nothing).
    EXPECT_GT(std::fabs(two.total[n - 1].nn - one.total[n - 1].nn), 1e-3 * one.total[n - 1].nn);
}

// Monte Carlo of the sources: R per station, S per leg, W and G per well; tools A, B, A.
TEST(SurveyProgram, MonteCarloOfTheSourcesMatchesTheAnalyticCovariance) {
    const auto a = model("tests/data/program/mc-tool-a.yaml");
    const auto b = model("tests/data/program/mc-tool-b.yaml");
    eou::Survey s;
    s.source = "synthetic";
    const int n = 31;
    for (int k = 0; k < n; ++k) {
        s.md.push_back(30.0 * k);
        s.inc.push_back((10.0 + 1.6 * k) * kDeg);
        s.azi.push_back((20.0 + 2.0 * k) * kDeg);
    }
    const double legs_to[3] = {300.0, 600.0, kInf};
    const eou::WellTools tools = program({{&a, 300.0}, {&b, 600.0}, {&a, kInf}});
    eou::RunSettings rs;
    rs.method = eou::PositionMethod::BalancedTangential;
    const auto res = eou::run_well(tools, s, rs);

    auto leg_of = [&](int k) { return s.md[k] <= legs_to[0] ? 0 : s.md[k] <= legs_to[1] ? 1 : 2; };
    const eou::ToolModel *by_leg[3] = {&a, &b, &a};
    auto sigma = [&](int leg, const char *code) {
        for (const auto &t : by_leg[leg]->terms)
            if (t.code == code) return t.magnitude;
        return 0.0;
    };
    auto position = [&](const std::vector<double> &d, const std::vector<double> &i,
                        const std::vector<double> &z, int upto) {
        std::array<double, 3> r{0, 0, 0};
        for (int k = 1; k <= upto; ++k) {
            const double h = 0.5 * (d[k] - d[k - 1]);
            r[0] += h * (std::sin(i[k - 1]) * std::cos(z[k - 1]) + std::sin(i[k]) * std::cos(z[k]));
            r[1] += h * (std::sin(i[k - 1]) * std::sin(z[k - 1]) + std::sin(i[k]) * std::sin(z[k]));
            r[2] += h * (std::cos(i[k - 1]) + std::cos(i[k]));
        }
        return r;
    };
    const int probe[3] = {7, 16, 30}; // one station in each leg
    const double lambda = 1e-5;       // small perturbations: the linear model is exact to O(λ)
    std::mt19937_64 rng(20261217);
    std::normal_distribution<double> z01;
    const int samples = 40000;
    double m2[3][3][3] = {}; // [probe][i][j]
    std::vector<double> d(n), inc(n), azi(n);
    for (int it = 0; it < samples; ++it) {
        const double es[3] = {z01(rng), z01(rng), z01(rng)}; // T-S per leg
        const double ew = z01(rng), eg = z01(rng);          // T-W, T-G per well
        for (int k = 0; k < n; ++k) {
            d[k] = s.md[k];
            inc[k] = s.inc[k];
            azi[k] = s.azi[k];
            if (k == 0) continue; // the tie-on carries no error
            const int l = leg_of(k);
            d[k] += lambda * (sigma(l, "T-R") * z01(rng) + sigma(l, "T-G") * s.md[k] * eg);
            inc[k] += lambda * sigma(l, "T-S") * es[l];
            azi[k] += lambda * sigma(l, "T-W") * ew;
        }
        for (int p = 0; p < 3; ++p) {
            const auto r1 = position(d, inc, azi, probe[p]);
            const auto r0 = position(s.md, s.inc, s.azi, probe[p]);
            double e[3];
            for (int c = 0; c < 3; ++c) e[c] = (r1[c] - r0[c]) / lambda;
            for (int i = 0; i < 3; ++i)
                for (int j = 0; j < 3; ++j) m2[p][i][j] += e[i] * e[j];
        }
    }
    for (int p = 0; p < 3; ++p) {
        const eou::Cov6 &c = res.rows[probe[p]].cov;
        const double an[3][3] = {{c.nn, c.ne, c.nv}, {c.ne, c.ee, c.ev}, {c.nv, c.ev, c.vv}};
        for (int i = 0; i < 3; ++i)
            for (int j = i; j < 3; ++j) {
                const double mc = m2[p][i][j] / samples;
                // Standard error of a sample covariance of normal variables.
                const double se = std::sqrt((an[i][i] * an[j][j] + an[i][j] * an[i][j]) / samples);
                EXPECT_NEAR(mc, an[i][j], 4.5 * se)
                    << "station " << probe[p] << " (leg " << leg_of(probe[p]) + 1 << ") component "
                    << i << j;
            }
    }
}

TEST(SurveyProgram, StreamingAndInMemoryGiveTheSameBits) {
    // 200,001 stations: several 65,536-station chunks, legs ending inside and at chunk edges.
    const auto m4 = model("models/iscwsa-mwd-rev4.yaml");
    const auto m5 = model("models/iscwsa-mwd-rev5.yaml");
    std::string csv = "# latitude_deg: 60\n# btotal_nT: 50000\n# dip_deg: 72\n# declination_deg: 0\n"
                      "md,inc,azi\n";
    eou::Survey s;
    for (int k = 0; k <= 200000; ++k) {
        const double md = 10.0 * k, inc = k == 0 ? 0.0 : 30.0 + 20.0 * std::sin(k * 1e-3);
        const double azi = std::fmod(40.0 + 0.01 * k, 360.0);
        csv += eou::io::number_text(md, 17) + "," + eou::io::number_text(inc, 17) + "," +
               eou::io::number_text(azi, 17) + "\n";
    }
    const std::string path = eou::test::scratch_dir() + "long.csv";
    eou::test::write_file(path, csv);
    const eou::Survey whole = eou::io::read_survey_csv_file(path, std::cin).survey;
    const eou::WellTools tools =
        program({{&m5, 655360.0}, {&m4, 655370.0}, {&m5, 1310700.0}, {&m4, kInf}});
    eou::RunSettings rs;
    const auto mem = eou::run_well(tools, whole, rs);

    eou::io::SurveyCsvFile file(path, std::cin, {});
    struct Src : eou::StationSource {
        eou::io::SurveyCsvFile &f;
        explicit Src(eou::io::SurveyCsvFile &x) : f(x) {}
        const eou::Survey &header() const override { return f.reader().header(); }
        std::size_t read(eou::Survey &c, std::size_t max) override { return f.reader().read(c, max); }
        bool done() const override { return f.reader().done(); }
    } src(file);
    eou::WellRun run(tools, src, rs);
    eou::WellRun::Block b;
    std::size_t k = 0;
    while (run.next(b))
        for (const auto &r : b.rows) {
            ASSERT_LT(k, mem.rows.size());
            const auto x = arr(r.cov), y = arr(mem.rows[k].cov);
            for (int c = 0; c < 6; ++c) ASSERT_TRUE(same_bits(x[c], y[c])) << "station " << k;
            ASSERT_EQ(r.leg, mem.rows[k].leg);
            ++k;
        }
    EXPECT_EQ(k, mem.rows.size());
    EXPECT_EQ(mem.rows[65536].leg, 0u);
    EXPECT_EQ(mem.rows[65537].leg, 1u);
    EXPECT_EQ(mem.rows[65538].leg, 2u);
    EXPECT_EQ(mem.rows.back().leg, 3u);
}

TEST(SurveyProgram, TieOnCovarianceIsAddedAndThePositionPlacesStationZero) {
    const auto m = model("models/iscwsa-mwd-rev5.yaml");
    const auto s = read_survey("surveys/iscwsa-1.csv");
    eou::RunSettings rs;
    const auto plain = eou::run_well(eou::WellTools(m), s, rs);
    eou::WellTools t = program({{&m, kInf}});
    t.tie_on.north = 100.0;
    t.tie_on.east = -50.0;
    t.tie_on.cov = {1.0, 2.0, 0.5, 0.1, 0.0, -0.2};
    t.tie_on.has_cov = true;
    const auto tied = eou::run_well(t, s, rs);
    for (std::size_t k : {std::size_t{0}, std::size_t{100}, s.size() - 1}) {
        EXPECT_DOUBLE_EQ(tied.rows[k].cov.nn, plain.rows[k].cov.nn + 1.0);
        EXPECT_DOUBLE_EQ(tied.rows[k].cov.ee, plain.rows[k].cov.ee + 2.0);
        EXPECT_DOUBLE_EQ(tied.rows[k].cov.ev, plain.rows[k].cov.ev - 0.2);
        EXPECT_NEAR(tied.rows[k].north, plain.rows[k].north + 100.0, 1e-9);
        EXPECT_NEAR(tied.rows[k].east, plain.rows[k].east - 50.0, 1e-9);
        EXPECT_DOUBLE_EQ(tied.rows[k].tvd, plain.rows[k].tvd);
    }
}

void expect_input_error(const eou::WellTools &t, const eou::Survey &s, const std::string &needle) {
    try {
        eou::run_well(t, s, eou::RunSettings{});
        ADD_FAILURE() << "no error; expected one containing: " << needle;
    } catch (const eou::InputError &e) {
        EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
    }
}

TEST(SurveyProgram, BadLegsAreRefusedWithTheLegAndTheStation) {
    const auto m = model("models/iscwsa-mwd-rev5.yaml");
    const auto s = read_survey("surveys/iscwsa-1.csv"); // 0 .. 8000 m every 30 m
    expect_input_error(program({{&m, 1000.0}}), s, "is below the last leg of the program");
    expect_input_error(program({{&m, 1000.0}, {&m, 1010.0}, {&m, kInf}}), s,
                       "leg 2 (to MD 1010 m) covers no station");
    expect_input_error(program({{&m, 1000.0}, {&m, 900.0}, {&m, kInf}}), s,
                       "expected to_md strictly increasing");
    expect_input_error(program({{&m, 20000.0}, {&m, kInf}}), s, "leg 2 (to MD end) covers no station");
    // The station's line is named.
    try {
        eou::run_well(program({{&m, 1000.0}}), s, eou::RunSettings{});
    } catch (const eou::InputError &e) {
        EXPECT_EQ(e.where().line, s.line_of(34)) << e.what(); // MD 1020 m
    }
}

TEST(SurveyProgramFile, ReadsLegsWellAndTieOnAndNamesBadKeys) {
    const auto p = eou::io::read_program_string(
        "program_format: 1\nname: X\nsurvey: s.csv\nwell: {latitude_deg: 60, btotal_nT: 50000}\n"
        "tie_on: {north_m: 1, east_m: 2, tvd_m: 3, cov_m2: [1, 1, 1, 0, 0, 0]}\n"
        "legs:\n  - {model: a.yaml, to_md: 500, name: top}\n  - {model: b.yaml, to_md: end}\n",
        "p.yaml", "dir");
    ASSERT_EQ(p.legs.size(), 2u);
    EXPECT_EQ(p.legs[0].model, "dir/a.yaml");
    EXPECT_DOUBLE_EQ(*p.legs[0].to_md, 500.0);
    EXPECT_EQ(p.legs[0].name, "top");
    EXPECT_EQ(p.legs[0].where.line, 7);
    EXPECT_FALSE(p.legs[1].to_md);
    EXPECT_EQ(p.survey, "dir/s.csv");
    EXPECT_DOUBLE_EQ(*p.well.latitude, 60 * kDeg);
    EXPECT_TRUE(p.tie_on.has_cov);
    EXPECT_DOUBLE_EQ(*p.tie_on.tvd, 3.0);

    auto refuses = [](const std::string &text, const std::string &needle, int line) {
        try {
            eou::io::read_program_string(text, "p.yaml", "");
            ADD_FAILURE() << "accepted: " << text;
        } catch (const eou::InputError &e) {
            EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
            EXPECT_EQ(e.where().line, line) << e.what();
        }
    };
    refuses("program_format: 1\nlegs:\n  - {model: a.yaml, to_md: 5, colour: red}\n",
            "unknown key 'legs[0].colour'", 3);
    refuses("program_format: 1\nlegs:\n  - {model: a.yaml, to_md: end}\n  - {model: b.yaml, to_md: 9}\n",
            "expected 'end' only on the last leg", 3);
    refuses("program_format: 1\nlegs:\n  - {model: a.yaml, to_md: 50}\n  - {model: b.yaml, to_md: 40}\n",
            "expected to_md strictly increasing", 4);
    refuses("program_format: 1\nlegs:\n  - {model: a.yaml}\n", "to_md is missing", 3);
    refuses("program_format: 1\nwell: {dip: 70}\nlegs:\n  - {model: a.yaml, to_md: end}\n",
            "unknown key 'well.dip'", 2);
    refuses("program_format: 1\ntie_on: {cov_m2: [1, 1, 1, 5, 0, 0]}\nlegs:\n  - {model: a.yaml, to_md: end}\n",
            "is not a covariance", 2);
    refuses("program_format: 2\nlegs: []\n", "program_format must be 1", 1);
    refuses("program_format: 1\nlegs:\n  - {model: a.yaml, to_md: 5}\nlegs: []\n", "duplicate", 4);
}

TEST(SurveyProgramFile, LegOptionSplitsAtTheLastColon) {
    const auto l = eou::io::parse_leg_option("C:/models/x.yaml:500", 0);
    EXPECT_EQ(l.model, "C:/models/x.yaml");
    EXPECT_DOUBLE_EQ(*l.to_md, 500.0);
    EXPECT_FALSE(eou::io::parse_leg_option("x.yaml:end", 1).to_md);
    EXPECT_THROW(eou::io::parse_leg_option("x.yaml", 0), eou::InputError);
    EXPECT_THROW(eou::io::parse_leg_option("x.yaml:-5", 0), eou::InputError);
    EXPECT_THROW(eou::io::parse_leg_option("x.yaml:5m", 0), eou::InputError);
}

} // namespace

namespace {

// Sidetrack (docs/survey-program.md §5): the program's rows equal a one-well run of the parent's
// stations to the KOP plus the sidetrack's stations, with the parent's legs cut at the KOP,
// written out by hand here (the KOP at 2025 m lies between parent stations at 2010 m (54°, 75°)
// and 2040 m (56°, 75°): same azimuth, so the minimum-curvature direction there is 55°, 75°).
TEST(Sidetrack, EqualsAOneWellRunOfParentToKopPlusOwnStations) {
    std::string combined;
    {
        std::istringstream parent(eou::test::read_file(source_path("surveys/iscwsa-1.csv")));
        std::string line;
        bool header = false;
        while (std::getline(parent, line)) {
            if (line.empty()) continue;
            if (line[0] == '#') {
                combined += line + "\n";
                continue;
            }
            if (!header) {
                header = true;
                combined += "md,inc,azi\n"; // the sidetrack's TVD is computed, not listed
                continue;
            }
            std::istringstream f(line);
            std::string md, inc, azi;
            std::getline(f, md, ',');
            std::getline(f, inc, ',');
            std::getline(f, azi, ',');
            if (std::stod(md) < 2025) combined += md + "," + inc + "," + azi + "\n";
        }
        combined += "2025,55,75\n";
        std::istringstream own(eou::test::read_file(source_path("tests/data/program/a12-st1.csv")));
        while (std::getline(own, line))
            if (!line.empty() && line[0] != '#' && line[0] != 'm') combined += line + "\n";
    }
    const std::string path = eou::test::scratch_dir() + "combined.csv";
    eou::test::write_file(path, combined);
    const auto side = eou::test::run_cli({"run", "--program", "tests/data/program/a12-st1.program.yaml"});
    const auto one = eou::test::run_cli({"run", "--leg", "models/owsg-gyro-ns.yaml:900", "--leg",
                                         "models/iscwsa-mwd-rev5.yaml:2025", "--leg",
                                         "models/iscwsa-mwd-rev5.yaml:end", "--survey", path});
    ASSERT_EQ(side.exit_code, 0) << side.err;
    ASSERT_EQ(one.exit_code, 0) << one.err;
    auto rows = [](const std::string &out) {
        std::vector<std::string> r;
        std::istringstream in(out);
        std::string line;
        while (std::getline(in, line))
            if (!line.empty() && line[0] != '#') r.push_back(line);
        return r;
    };
    const auto a = rows(side.out), b = rows(one.out);
    ASSERT_EQ(a.size(), b.size());
    ASSERT_GT(a.size(), 100u);
    for (std::size_t k = 0; k < a.size(); ++k) EXPECT_EQ(a[k], b[k]) << "row " << k;
}

TEST(Sidetrack, KopOutsideTheParentAndLegsAboveTheKopAreRefused) {
    const auto m = model("models/iscwsa-mwd-rev5.yaml");
    const auto parent = read_survey("surveys/iscwsa-1.csv");
    const auto own = read_survey("tests/data/program/a12-st1.csv");
    const eou::WellTools pt = program({{&m, kInf}});
    const eou::SourceLocation where{"st.yaml", 5, 9, "kop_md"};
    try {
        eou::make_sidetrack(parent, pt, 9000.0, own, program({{&m, kInf}}), where);
        ADD_FAILURE() << "KOP below the parent accepted";
    } catch (const eou::InputError &e) {
        EXPECT_NE(std::string(e.what()).find("st.yaml:5:9: kop_md = 9000 m is outside the parent"),
                  std::string::npos)
            << e.what();
    }
    EXPECT_THROW(eou::make_sidetrack(parent, pt, 2025.0, own, program({{&m, 2000.0}, {&m, kInf}}), where),
                 eou::InputError);
    // At a parent station the KOP is that station; own stations at or above it are dropped.
    const auto w = eou::make_sidetrack(parent, pt, 2040.0, own, program({{&m, kInf}}), where);
    EXPECT_FALSE(w.kop_interpolated);
    EXPECT_EQ(w.own_dropped, 1u);
    EXPECT_DOUBLE_EQ(w.survey.md[w.kop_index], 2040.0);
    EXPECT_DOUBLE_EQ(w.survey.inc[w.kop_index], parent.inc[68]);
    ASSERT_EQ(w.tools.legs.size(), 2u);
    EXPECT_DOUBLE_EQ(w.tools.legs[0].to_md, 2040.0);
}

// The interpolated KOP lies on the parent's minimum-curvature arc: integrating from the parent
// station above through the KOP to the parent station below lands where the parent does.
TEST(Sidetrack, InterpolatedKopLiesOnTheParentArc) {
    const auto m = model("models/iscwsa-mwd-rev5.yaml");
    const auto parent = read_survey("surveys/iscwsa-2.csv"); // builds and turns
    const auto own = read_survey("tests/data/program/a12-st1.csv");
    std::size_t j = 1;
    while (j < parent.size() && !(std::fabs(parent.azi[j] - parent.azi[j - 1]) > 0.5 * kDeg &&
                                  std::fabs(parent.inc[j] - parent.inc[j - 1]) > 0.1 * kDeg))
        ++j;
    ASSERT_LT(j, parent.size());
    const double kop = parent.md[j - 1] + 0.37 * (parent.md[j] - parent.md[j - 1]);
    eou::Survey own2 = own;
    own2.azimuth_reference = parent.azimuth_reference;
    for (auto &md : own2.md) md += parent.md[j] + 30.0 - own.md.front();
    const auto w = eou::make_sidetrack(parent, program({{&m, kInf}}), kop, own2, program({{&m, kInf}}), {});
    ASSERT_TRUE(w.kop_interpolated);
    const double dl = eou::dogleg(parent.inc[j - 1], parent.azi[j - 1], parent.inc[j], parent.azi[j]);
    ASSERT_GT(dl, 0.5 * kDeg) << "the test course must curve";
    double n1, e1, v1, n2, e2, v2;
    eou::PositionIntegrator direct(eou::PositionMethod::MinimumCurvature);
    direct.add(parent.md[j - 1], parent.inc[j - 1], parent.azi[j - 1], n1, e1, v1);
    direct.add(parent.md[j], parent.inc[j], parent.azi[j], n1, e1, v1);
    eou::PositionIntegrator via(eou::PositionMethod::MinimumCurvature);
    via.add(parent.md[j - 1], parent.inc[j - 1], parent.azi[j - 1], n2, e2, v2);
    via.add(kop, w.survey.inc[w.kop_index], w.survey.azi[w.kop_index], n2, e2, v2);
    via.add(parent.md[j], parent.inc[j], parent.azi[j], n2, e2, v2);
    EXPECT_NEAR(n2, n1, 1e-9);
    EXPECT_NEAR(e2, e1, 1e-9);
    EXPECT_NEAR(v2, v1, 1e-9);
}

} // namespace

namespace {

// The parent/sidetrack pair (docs/survey-program.md §5) against a Monte Carlo of the sources:
// the parent's stations to the last shared one carry the same draws in both wells, S of the
// shared legs and W/G are one draw each, the rest independent. Tools A (to 300 m), B below, and
// the sidetrack's own leg A; kick-off at a parent station and between two.
void check_pair_by_monte_carlo(double kop, bool random_only = false) {
    const auto a = model(random_only ? "tests/data/program/mc-tool-r.yaml" : "tests/data/program/mc-tool-a.yaml");
    const auto b = model(random_only ? "tests/data/program/mc-tool-r.yaml" : "tests/data/program/mc-tool-b.yaml");
    eou::Survey parent, own;
    parent.source = "parent";
    own.source = "sidetrack";
    for (int k = 0; k <= 30; ++k) {
        parent.md.push_back(30.0 * k);
        parent.inc.push_back((10.0 + 1.6 * k) * kDeg);
        parent.azi.push_back((20.0 + 2.0 * k) * kDeg);
    }
    const double own_first = random_only ? kop + 10.0 : 460.0; // 10 m: another next interval
    for (int k = 0; k <= 20; ++k) { // leaves the parent sharply (about 25° at once)
        own.md.push_back(own_first + 30.0 * k);
        own.inc.push_back((50.0 - 0.8 * k) * kDeg);
        own.azi.push_back((75.0 - 3.0 * k) * kDeg);
    }
    const eou::WellTools pt = program({{&a, 300.0}, {&b, kInf}});
    const auto side = eou::make_sidetrack(parent, pt, kop, own, program({{&a, kInf}}), {});
    const std::size_t m = side.kop_interpolated ? side.kop_index - 1 : side.kop_index;
    eou::RunSettings rs;
    rs.method = eou::PositionMethod::BalancedTangential;
    const eou::SharedWellPair pair(pt, parent, side.tools, side.survey, m, rs);
    const eou::Survey &st = side.survey;

    auto sigma = [](const eou::ToolModel &mod, const char *code) {
        for (const auto &t : mod.terms)
            if (t.code == code) return t.magnitude;
        return 0.0;
    };
    // Leg and model of each station: parent legs (A to 300 m, B below); sidetrack below the KOP: A.
    auto parent_model = [&](double md) -> const eou::ToolModel & { return md <= 300.0 ? a : b; };
    auto position = [](const std::vector<double> &d, const std::vector<double> &i,
                       const std::vector<double> &z, std::size_t upto) {
        std::array<double, 3> r{0, 0, 0};
        for (std::size_t k = 1; k <= upto; ++k) {
            const double h = 0.5 * (d[k] - d[k - 1]);
            r[0] += h * (std::sin(i[k - 1]) * std::cos(z[k - 1]) + std::sin(i[k]) * std::cos(z[k]));
            r[1] += h * (std::sin(i[k - 1]) * std::sin(z[k - 1]) + std::sin(i[k]) * std::sin(z[k]));
            r[2] += h * (std::cos(i[k - 1]) + std::cos(i[k]));
        }
        return r;
    };
    const std::vector<std::pair<std::size_t, std::size_t>> probes =
        random_only ? std::vector<std::pair<std::size_t, std::size_t>>{{m, m}, {m + 1, m + 1}, {m + 3, m + 2}, {m, m + 2}}
                    : std::vector<std::pair<std::size_t, std::size_t>>{
                          {m, m}, {m, m + 4}, {m + 3, m}, {25, m + 10}, {30, st.size() - 1}};
    const double lambda = 1e-5;
    std::mt19937_64 rng(kop == 450.0 ? 7 : 11);
    std::normal_distribution<double> z01;
    const int samples = 40000;
    std::vector<std::array<double, 9>> m2(probes.size(), std::array<double, 9>{});
    std::vector<std::array<double, 9>> mx(probes.size(), std::array<double, 9>{}); // E[ΔrA ΔrBᵀ]
    std::vector<double> da(parent.size()), ia(parent.size()), aa(parent.size());
    std::vector<double> db(st.size()), ib(st.size()), ab(st.size());
    std::vector<double> rr(parent.size()), ri(parent.size());
    for (int it = 0; it < samples; ++it) {
        const double s1 = z01(rng), s2 = z01(rng), s3 = z01(rng), w = z01(rng), g = z01(rng);
        for (std::size_t k = 0; k < parent.size(); ++k) {
            rr[k] = z01(rng);
            ri[k] = z01(rng);
        }
        // r: the station's depth draw; r2: its inclination draw (T-RI, random tools only).
        auto perturb = [&](const eou::ToolModel &mod, double md, double r, double r2, double s,
                           double &d, double &i, double &z) {
            d += lambda * (sigma(mod, "T-R") * r + sigma(mod, "T-G") * md * g);
            i += lambda * (sigma(mod, "T-S") * s + sigma(mod, "T-RI") * r2);
            z += lambda * sigma(mod, "T-W") * w;
        };
        for (std::size_t k = 0; k < parent.size(); ++k) {
            da[k] = parent.md[k];
            ia[k] = parent.inc[k];
            aa[k] = parent.azi[k];
            if (k == 0) continue;
            const auto &mod = parent_model(parent.md[k]);
            perturb(mod, parent.md[k], rr[k], ri[k], &mod == &a ? s1 : s2, da[k], ia[k], aa[k]);
        }
        for (std::size_t k = 0; k < st.size(); ++k) {
            db[k] = st.md[k];
            ib[k] = st.inc[k];
            ab[k] = st.azi[k];
            if (k == 0) continue;
            if (k <= m) { // shared station: the parent's draws
                db[k] = da[k];
                ib[k] = ia[k];
                ab[k] = aa[k];
            } else if (k == side.kop_index) { // interpolated KOP: parent's leg, own R draw
                const auto &mod = parent_model(st.md[k]);
                const double r1 = z01(rng), r2 = z01(rng);
                perturb(mod, st.md[k], r1, r2, &mod == &a ? s1 : s2, db[k], ib[k], ab[k]);
            } else {
                const double r1 = z01(rng), r2 = z01(rng);
                perturb(a, st.md[k], r1, r2, s3, db[k], ib[k], ab[k]);
            }
        }
        for (std::size_t p = 0; p < probes.size(); ++p) {
            const auto [pa, qb] = probes[p];
            const auto ra1 = position(da, ia, aa, pa), ra0 = position(parent.md, parent.inc, parent.azi, pa);
            const auto rb1 = position(db, ib, ab, qb), rb0 = position(st.md, st.inc, st.azi, qb);
            double e[3], ea[3], eb[3];
            for (int c = 0; c < 3; ++c) {
                ea[c] = (ra1[c] - ra0[c]) / lambda;
                eb[c] = (rb1[c] - rb0[c]) / lambda;
                e[c] = ea[c] - eb[c];
            }
            for (int i = 0; i < 3; ++i)
                for (int j = 0; j < 3; ++j) {
                    m2[p][i * 3 + j] += e[i] * e[j];
                    mx[p][i * 3 + j] += ea[i] * eb[j];
                }
        }
    }
    for (std::size_t p = 0; p < probes.size(); ++p) {
        const auto [pa, qb] = probes[p];
        const eou::Cov6 c = pair.relative(pa, qb);
        const double an[3][3] = {{c.nn, c.ne, c.nv}, {c.ne, c.ee, c.ev}, {c.nv, c.ev, c.vv}};
        for (int i = 0; i < 3; ++i)
            for (int j = i; j < 3; ++j) {
                const double mc = m2[p][i * 3 + j] / samples;
                const double se = std::sqrt((an[i][i] * an[j][j] + an[i][j] * an[i][j]) / samples);
                EXPECT_NEAR(mc, an[i][j], 4.5 * se + 1e-12)
                    << "KOP " << kop << ", parent station " << pa << ", sidetrack station " << qb
                    << ", component " << i << j;
            }
        // The cross covariance itself, component by component.
        const auto x = pair.cross(pa, qb);
        const eou::Cov6 &ca = pair.rows_a()[pa].cov, &cb = pair.rows_b()[qb].cov;
        const double va[3] = {ca.nn, ca.ee, ca.vv}, vb[3] = {cb.nn, cb.ee, cb.vv};
        for (int i = 0; i < 3; ++i)
            for (int j = 0; j < 3; ++j) {
                const double xv = x[static_cast<std::size_t>(i * 3 + j)];
                const double se = std::sqrt((va[i] * vb[j] + xv * xv) / samples);
                EXPECT_NEAR(mx[p][i * 3 + j] / samples, xv, 4.5 * se + 1e-12)
                    << "cross, KOP " << kop << ", stations " << pa << "/" << qb << ", " << i << j;
            }
    }
    if (!side.kop_interpolated) {
        // At the KOP both wells are one point with one error: the relative covariance is 0.
        const eou::Cov6 z = pair.relative(m, m);
        for (double v : {z.nn, z.ee, z.vv, z.ne, z.nv, z.ev}) EXPECT_NEAR(v, 0.0, 1e-12);
    }
}

TEST(SidetrackPair, RelativeCovarianceMatchesAMonteCarloKopAtAStation) { check_pair_by_monte_carlo(450.0); }
TEST(SidetrackPair, RelativeCovarianceMatchesAMonteCarloKopBetweenStations) { check_pair_by_monte_carlo(437.0); }
// Random errors only, kicked off near the top: the shared random sources (and the different
// error of the last shared station, whose next interval differs) dominate the cross covariance.
TEST(SidetrackPair, SharedRandomSourcesMatchAMonteCarlo) { check_pair_by_monte_carlo(60.0, true); }

} // namespace

namespace {

// The survey's leg column places the legs by name (docs/survey-program.md §3): the same legs as
// the to_md program give the same rows.
TEST(SurveyProgramFile, LegColumnGivesTheSameRowsAsToMd) {
    const auto by_column = eou::test::run_cli({"run", "--program", "tests/data/program/a12-by-column.program.yaml"});
    const auto by_md = eou::test::run_cli({"run", "--program", "tests/data/program/a12.program.yaml"});
    ASSERT_EQ(by_column.exit_code, 0) << by_column.err;
    ASSERT_EQ(by_md.exit_code, 0) << by_md.err;
    auto rows = [](const std::string &out) {
        std::string r;
        std::istringstream in(out);
        std::string line;
        while (std::getline(in, line))
            if (!line.empty() && line[0] != '#') r += line + "\n";
        return r;
    };
    EXPECT_EQ(rows(by_column.out), rows(by_md.out));
    EXPECT_GT(rows(by_md.out).size(), 10000u);
}

} // namespace
