// The well-run façade (run.hpp), the derived station quantities (station_row.hpp), the tolerance
// policies (tolerance.hpp) and the one JSON table schema of every subcommand (io/table.hpp).
#include "test_util.hpp"

#include "eou/io/compass_ipm.hpp"
#include "eou/io/ipm_yaml.hpp"
#include "eou/io/survey_csv.hpp"
#include "eou/run.hpp"
#include "eou/station_row.hpp"
#include "eou/tolerance.hpp"
#include "eou/units.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <fstream>
#include <set>

namespace {

using eou::test::run_cli;
using eou::test::source_path;

constexpr double kDeg = eou::units::kDeg;

// Unit vector (N, E, V) of azimuth `azi` and inclination `inc` from vertical down (rad).
std::array<double, 3> direction(double azi, double inc) {
    return {std::sin(inc) * std::cos(azi), std::sin(inc) * std::sin(azi), std::cos(inc)};
}

// C = R diag(a², b², c²) Rᵀ with the columns of R the axis directions.
eou::Cov6 rotated(const std::array<std::array<double, 3>, 3> &q, const double (&len)[3]) {
    double m[3][3] = {};
    for (int k = 0; k < 3; ++k)
        for (int i = 0; i < 3; ++i)
            for (int j = 0; j < 3; ++j)
                m[i][j] += len[k] * len[k] * q[k][i] * q[k][j];
    return {m[0][0], m[1][1], m[2][2], m[0][1], m[0][2], m[1][2]};
}

// Hand case: axis 1 at azimuth 30°, inclination 60°; axis 2 at azimuth 210°, inclination 30°
// (u1·u2 = −sin60 sin30 + cos60 cos30 = cos 90° = 0); axis 3 = u1 × u2 = (0.5, −√3/2, 0):
// horizontal at azimuth 300° (or 120°: a horizontal axis has no down-pointing sense).
TEST(StationRow, EllipsoidAxesAndDirectionsOfAHandRotatedCovariance) {
    const auto u1 = direction(30 * kDeg, 60 * kDeg), u2 = direction(210 * kDeg, 30 * kDeg);
    const std::array<double, 3> u3 = {u1[1] * u2[2] - u1[2] * u2[1], u1[2] * u2[0] - u1[0] * u2[2],
                                      u1[0] * u2[1] - u1[1] * u2[0]};
    EXPECT_NEAR(u3[0], 0.5, 1e-15);
    EXPECT_NEAR(u3[1], -std::sqrt(3.0) / 2, 1e-15);
    EXPECT_NEAR(u3[2], 0.0, 1e-15);
    const double len[3] = {3.0, 2.0, 1.0}; // m, 1 sigma
    const eou::Cov6 c = rotated({u1, u2, u3}, len);
    const eou::StationUncertainty u = eou::derive(c, 2.0);
    EXPECT_NEAR(u.ellipsoid.axis[0], 6.0, 1e-12);
    EXPECT_NEAR(u.ellipsoid.axis[1], 4.0, 1e-12);
    EXPECT_NEAR(u.ellipsoid.axis[2], 2.0, 1e-12);
    EXPECT_NEAR(u.ellipsoid.azimuth[0] / kDeg, 30.0, 1e-9);
    EXPECT_NEAR(u.ellipsoid.inclination[0] / kDeg, 60.0, 1e-9);
    EXPECT_NEAR(u.ellipsoid.azimuth[1] / kDeg, 210.0, 1e-9);
    EXPECT_NEAR(u.ellipsoid.inclination[1] / kDeg, 30.0, 1e-9);
    EXPECT_NEAR(std::fmod(u.ellipsoid.azimuth[2] / kDeg, 180.0), 120.0, 1e-6);
    EXPECT_NEAR(u.ellipsoid.inclination[2] / kDeg, 90.0, 1e-6);
    // Per-axis sigmas and the horizontal ellipse are K-scaled too; angles are not.
    EXPECT_DOUBLE_EQ(u.sigma_n, 2.0 * std::sqrt(c.nn));
    EXPECT_DOUBLE_EQ(u.sigma_v, 2.0 * std::sqrt(c.vv));
    const eou::HorizontalEllipse h1 = eou::horizontal_ellipse(c);
    EXPECT_DOUBLE_EQ(u.horizontal.major, 2.0 * h1.major);
    EXPECT_DOUBLE_EQ(u.horizontal.major_azi, h1.major_azi);
    // Without the ellipsoid (compare, report, overlap) the other quantities are the same bits.
    const eou::StationUncertainty v = eou::derive(c, 2.0, false);
    EXPECT_EQ(v.ellipsoid.axis[0], 0.0);
    EXPECT_EQ(v.sigma_e, u.sigma_e);
    EXPECT_EQ(v.horizontal.minor, u.horizontal.minor);
}

// A generic rotation (no axis horizontal): the directions come back for every axis.
TEST(StationRow, EllipsoidDirectionsOfAGenericRotation) {
    const double a = 0.4, b = -0.7, g = 1.1; // R = Rz(a) Ry(b) Rx(g)
    const double ca = std::cos(a), sa = std::sin(a), cb = std::cos(b), sb = std::sin(b),
                 cg = std::cos(g), sg = std::sin(g);
    const double r[3][3] = {{ca * cb, ca * sb * sg - sa * cg, ca * sb * cg + sa * sg},
                            {sa * cb, sa * sb * sg + ca * cg, sa * sb * cg - ca * sg},
                            {-sb, cb * sg, cb * cg}};
    std::array<std::array<double, 3>, 3> q;
    for (int k = 0; k < 3; ++k)
        for (int i = 0; i < 3; ++i)
            q[k][i] = r[i][k];
    const double len[3] = {0.9, 0.5, 0.2};
    const eou::StationUncertainty u = eou::derive(rotated(q, len), 1.0);
    for (int k = 0; k < 3; ++k) {
        auto v = q[k];
        if (v[2] < 0)
            for (double &x : v)
                x = -x;
        ASSERT_GT(v[2], 1e-3);
        double azi = std::atan2(v[1], v[0]);
        if (azi < 0)
            azi += 2 * eou::units::kPi;
        EXPECT_NEAR(u.ellipsoid.axis[k], len[k], 1e-12) << k;
        EXPECT_NEAR(u.ellipsoid.azimuth[k], azi, 1e-9) << k;
        EXPECT_NEAR(u.ellipsoid.inclination[k], std::acos(v[2]), 1e-9) << k;
    }
}

eou::StationRow station(double md, double north, double east) {
    eou::StationRow r;
    r.md = md;
    r.north = north;
    r.east = east;
    r.k_sigma.sigma_n = 0.2;
    r.k_sigma.sigma_e = 0.25;
    r.k_sigma.sigma_v = 0.1;
    r.k_sigma.horizontal.major = 0.3;
    return r;
}

// Hand values: MD 75 m, offset (0.6, 0.8) = 1.0 m; h=1:75 gives a 1.0 m limit.
TEST(ToleranceCheck, CapabilityJudgesKSigmaAsBuiltAddsTheOffset) {
    const eou::StationRow r = station(75.0, 0.6, 0.8);
    const auto h = eou::parse_tolerance("h=1:75"), n = eou::parse_tolerance("n=1m"),
               v = eou::parse_tolerance("tvd=1m");
    using P = eou::TolerancePolicy;
    using M = eou::HorizontalMetric;
    EXPECT_DOUBLE_EQ(eou::tolerance_value(h, {P::Capability, M::SemiMajor}, r), 0.3);
    EXPECT_DOUBLE_EQ(eou::tolerance_value(h, {P::Capability, M::Axis}, r), 0.25);
    EXPECT_DOUBLE_EQ(eou::tolerance_value(h, {P::AsBuilt, M::SemiMajor}, r), 1.3);
    EXPECT_DOUBLE_EQ(eou::tolerance_value(h, {P::AsBuilt, M::Axis}, r), 1.05);
    EXPECT_DOUBLE_EQ(eou::tolerance_value(n, {P::AsBuilt, M::SemiMajor}, r), 0.8);
    EXPECT_DOUBLE_EQ(eou::tolerance_value(v, {P::AsBuilt, M::SemiMajor}, r), 0.1);

    eou::ToleranceCheck cap({h, n}, {P::Capability, M::SemiMajor});
    eou::ToleranceCheck built({h, n}, {P::AsBuilt, M::SemiMajor});
    const eou::StationRow tie_on; // MD 0, no error: utilisation 0 against a 1:75 limit of 0
    for (auto *c : {&cap, &built}) {
        c->add(tie_on);
        c->add(r);
    }
    EXPECT_TRUE(cap.pass());
    EXPECT_DOUBLE_EQ(cap.worst(), 0.3);
    EXPECT_EQ(cap.worst_tolerance(), 0u);
    EXPECT_FALSE(built.pass());
    EXPECT_DOUBLE_EQ(built.worst(), 1.3);
    EXPECT_EQ(*built.first_exceeded_md(), 75.0);
    EXPECT_DOUBLE_EQ(built.outcomes()[0].first_exceeded_value, 1.3);
    EXPECT_NE(eou::policy_description({P::AsBuilt, M::SemiMajor}).find("as-built"),
              std::string::npos);
    EXPECT_NE(eou::policy_description({P::Capability, M::SemiMajor}).find("capability"),
              std::string::npos);
}

// The in-memory and the streaming forms of WellRun give the same rows, bit for bit.
class VectorSource : public eou::StationSource {
public:
    VectorSource(const eou::Survey &s, std::size_t chunk) : s_(s), chunk_(chunk) {}
    const eou::Survey &header() const override { return s_; }
    std::size_t read(eou::Survey &c, std::size_t max) override {
        const std::size_t n = std::min({max, chunk_, s_.size() - next_});
        for (std::size_t k = next_; k < next_ + n; ++k) {
            c.md.push_back(s_.md[k]);
            c.inc.push_back(s_.inc[k]);
            c.azi.push_back(s_.azi[k]);
            if (!s_.tvd.empty())
                c.tvd.push_back(s_.tvd[k]);
            if (!s_.time_s.empty())
                c.time_s.push_back(s_.time_s[k]);
            c.line.push_back(s_.line_of(k));
        }
        next_ += n;
        return n;
    }
    bool done() const override { return next_ == s_.size(); }

private:
    const eou::Survey &s_;
    std::size_t chunk_, next_ = 0;
};

TEST(WellRun, StreamingEqualsWholeWell) {
    const auto m = eou::io::load_model_file(source_path("models/iscwsa-mwd-rev5.yaml"));
    std::ifstream none;
    const auto s =
        eou::io::read_survey_csv_file(source_path("surveys/iscwsa-1.csv"), none, {}).survey;
    eou::RunSettings rs;
    rs.cli.btotal = 50000;
    rs.cli.dip = 72 * kDeg;
    rs.cli.declination = -4 * kDeg;
    const eou::WellResult whole = eou::run_well(eou::WellTools(m), s, rs);
    ASSERT_EQ(whole.rows.size(), s.size());
    VectorSource src(s, 7); // chunks of 7 stations; the window slides many times
    eou::WellRun run(eou::WellTools(m), src, rs);
    eou::WellRun::Block b;
    std::size_t k = 0;
    while (run.next(b))
        for (const auto &r : b.rows) {
            ASSERT_LT(k, whole.rows.size());
            const auto &w = whole.rows[k++];
            EXPECT_EQ(r.index, w.index);
            EXPECT_EQ(r.md, w.md);
            EXPECT_EQ(r.north, w.north);
            EXPECT_EQ(r.tvd, w.tvd);
            EXPECT_EQ(r.cov.nn, w.cov.nn);
            EXPECT_EQ(r.cov.ev, w.cov.ev);
            EXPECT_EQ(r.k_sigma.ellipsoid.axis[0], w.k_sigma.ellipsoid.axis[0]);
            EXPECT_EQ(r.k_sigma.ellipsoid.azimuth[2], w.k_sigma.ellipsoid.azimuth[2]);
        }
    EXPECT_EQ(k, s.size());
}

// Every subcommand that writes a table writes the same JSON schema: an object with "meta" (array
// of strings), "columns" (array of strings) and "rows" (array of objects keyed by column, every
// key a column, every value a number, string or null).
void expect_table_schema(const std::string &text, const std::string &what) {
    SCOPED_TRACE(what);
    const auto j = nlohmann::json::parse(text);
    ASSERT_TRUE(j.is_object());
    ASSERT_TRUE(j.contains("meta") && j["meta"].is_array());
    for (const auto &m : j["meta"])
        EXPECT_TRUE(m.is_string());
    ASSERT_TRUE(j.contains("columns") && j["columns"].is_array());
    std::set<std::string> cols;
    for (const auto &c : j["columns"])
        cols.insert(c.get<std::string>());
    ASSERT_TRUE(j.contains("rows") && j["rows"].is_array());
    ASSERT_FALSE(j["rows"].empty());
    for (const auto &r : j["rows"]) {
        ASSERT_TRUE(r.is_object());
        for (const auto &[k, v] : r.items()) {
            EXPECT_TRUE(cols.count(k)) << k;
            EXPECT_TRUE(v.is_number() || v.is_string() || v.is_null()) << k;
        }
    }
    for (const auto &[k, v] : j.items())
        EXPECT_TRUE(k == "title" || k == "meta" || k == "columns" || k == "rows") << k;
}

TEST(TableJson, EverySubcommandWritesTheSameSchema) {
    const std::vector<std::string> well = {"--btotal", "50000",         "--dip",
                                           "72",       "--declination", "-4"};
    auto with = [&](std::vector<std::string> a, bool w = true) {
        if (w)
            a.insert(a.end(), well.begin(), well.end());
        a.push_back("--format");
        a.push_back("json");
        return a;
    };
    std::vector<std::vector<std::string>> cases = {
        with({"run", "-m", "models/iscwsa-mwd-rev5.yaml", "-s", "surveys/iscwsa-1.csv"}),
        with({"run", "-m", "models/iscwsa-mwd-rev5.yaml", "-s", "surveys/iscwsa-1.csv",
              "--per-term"}),
        with({"compare", "-m", "models/iscwsa-mwd-rev5.yaml", "-s", "surveys/iscwsa-1.csv", "-t",
              "h=1:75", "--budget"}),
        with({"overlap", "--model", "tests/data/overlap/column.yaml", "--survey",
              "tests/data/overlap/col1.csv", "--survey", "tests/data/overlap/col2.csv", "--spacing",
              "0.75m", "--diameter", "1.2m", "--min-overlap", "0.8m"},
             false),
        with({"model", "show", "models/iscwsa-mwd-rev5.yaml"}, false),
        with({"calibrate", "--input", "tests/data/calibrate/thesis_table_III_1.csv"}, false),
        with({"ekf", "--scenario", "models/ekf/thesis-lab.yaml", "--runs", "3", "--seed", "3"},
             false),
    };
    // allan on a short synthetic rate log (white noise is enough to get a table).
    {
        const std::string dir = eou::test::temp_dir();
        std::string log = "gz_dps\n";
        unsigned x = 12345;
        for (int i = 0; i < 20000; ++i) {
            x = x * 1103515245u + 12345u;
            log += std::to_string(static_cast<int>((x >> 16) % 201) - 100) + "e-3\n";
        }
        eou::test::write_file(dir + "/log.csv", log);
        cases.push_back(with({"allan", "--input", dir + "/log.csv", "--rate", "100"}, false));
    }

    for (const auto &args : cases) {
        const auto r = run_cli(args);
        std::string what;
        for (const auto &a : args)
            what += a + " ";
        ASSERT_LE(r.exit_code, 1) << what << r.err;
        expect_table_schema(r.out, what);
    }
}

} // namespace
