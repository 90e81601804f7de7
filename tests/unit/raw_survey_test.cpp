// Raw readings -> stations (docs/raw-survey.md): synthetic logs generated here from known
// attitudes by rotation matrices (independent of the closed-form formulas under test), QC
// cases computed by hand, bad input, and the `eou survey | eou run` pipe.
#include "eou/error.hpp"
#include "eou/io/compass_ipm.hpp"
#include "eou/raw_survey.hpp"
#include "eou/run.hpp"
#include "eou/units.hpp"

#include "test_util.hpp"

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <random>
#include <sstream>

using namespace eou;

namespace {

constexpr double kG = 9.80665, kB = 50000.0, kDip = 60.0 * units::kDeg;

// Tool axes in NED: R = Rz(azi) Ry(inc) Rz(toolface); readings are Rᵀ v.
Vec3 reading(const Eigen::Vector3d& ned, double inc, double azi, double tf) {
    const Eigen::Matrix3d R = (Eigen::AngleAxisd(azi, Eigen::Vector3d::UnitZ()) *
                               Eigen::AngleAxisd(inc, Eigen::Vector3d::UnitY()) *
                               Eigen::AngleAxisd(tf, Eigen::Vector3d::UnitZ()))
                                  .toRotationMatrix();
    const Eigen::Vector3d r = R.transpose() * ned;
    return {r[0], r[1], r[2]};
}
const Eigen::Vector3d kGravity(0, 0, kG);
const Eigen::Vector3d kField(kB * std::cos(kDip), 0, kB * std::sin(kDip));

double angle_diff_deg(double a, double b) { return std::remainder(a - b, 2 * units::kPi) / units::kDeg; }

} // namespace

TEST(RawSurvey, ExactSyntheticReadingsGiveBackTheAttitude) {
    int checked = 0;
    for (double inc_deg = 0.5; inc_deg < 180; inc_deg += 7.25)
        for (double azi_deg = 0; azi_deg < 360; azi_deg += 17.5)
            for (double tf_deg : {0.0, 33.0, 90.0, 181.0, 275.5}) {
                const double inc = inc_deg * units::kDeg, azi = azi_deg * units::kDeg, tf = tf_deg * units::kDeg;
                const Vec3 g = reading(kGravity, inc, azi, tf), b = reading(kField, inc, azi, tf);
                const StationAttitude s = magnetic_attitude(g, b, 0.05 * units::kDeg);
                ASSERT_FALSE(s.vertical);
                EXPECT_NEAR(s.inc / units::kDeg, inc_deg, 1e-9);
                EXPECT_NEAR(angle_diff_deg(s.azi, azi), 0.0, 1e-9) << inc_deg << " " << azi_deg << " " << tf_deg;
                EXPECT_NEAR(angle_diff_deg(s.gravity_toolface, tf), 0.0, 1e-9);
                EXPECT_NEAR(s.gtotal, kG, 1e-12);
                EXPECT_NEAR(s.btotal, kB, 1e-8);
                EXPECT_NEAR(s.dip / units::kDeg, 60.0, 1e-9);
                ++checked;
            }
    EXPECT_GT(checked, 2000);
}

TEST(RawSurvey, GyrocompassingFromEarthRate) {
    // Earth rate in NED at latitude phi: Omega (cos phi, 0, -sin phi) (north and up).
    const double omega = 15.041 * units::kDeg; // rad/h
    for (double lat_deg : {-60.0, 0.0, 29.7, 60.4})
        for (double inc_deg : {5.0, 45.0, 90.0, 135.0})
            for (double azi_deg : {0.0, 45.0, 135.0, 270.0, 359.0}) {
                const double lat = lat_deg * units::kDeg, inc = inc_deg * units::kDeg, azi = azi_deg * units::kDeg;
                const Eigen::Vector3d w_ned(omega * std::cos(lat), 0, -omega * std::sin(lat));
                const Vec3 g = reading(kGravity, inc, azi, 1.0), w = reading(w_ned, inc, azi, 1.0);
                EXPECT_NEAR(angle_diff_deg(azimuth_from(g, w), azi), 0.0, 1e-9)
                    << lat_deg << " " << inc_deg << " " << azi_deg;
            }
}

TEST(RawSurvey, AxesConvention) {
    const AxesConvention a = parse_axes("-y,x,-z");
    const Vec3 v = a.apply({1, 2, 3}); // reading 0 is -y, reading 1 is x, reading 2 is -z
    EXPECT_EQ(v[0], 2);
    EXPECT_EQ(v[1], -1);
    EXPECT_EQ(v[2], -3);
    EXPECT_THROW(parse_axes("x,x,z"), Error);
    EXPECT_THROW(parse_axes("x,y"), Error);
    EXPECT_THROW(parse_axes("x,y,w"), Error);
    EXPECT_THROW(parse_axes("x,y,z,"), Error);
}

TEST(RawSurvey, VerticalStationHasNoAzimuth) {
    const Vec3 g{0, 0, kG}, b = reading(kField, 0.0, 0.3, 0.0);
    const StationAttitude s = magnetic_attitude(g, b, 0.05 * units::kDeg);
    EXPECT_TRUE(s.vertical);
    EXPECT_EQ(s.azi, 0.0);
    EXPECT_EQ(s.gravity_toolface, 0.0);
    EXPECT_NEAR(s.dip / units::kDeg, 60.0, 1e-9); // dip and Btotal do not need an azimuth
}

// The derived 3-sigma QC limits hold for ~99.73 % of Monte-Carlo draws of the model's own
// sensor errors (ISCWSA MWD Rev 5 magnitudes: per-axis bias and scale factor of both triads).
// 20000 draws per attitude, fixed seed; binomial tolerance 4 standard errors (±0.15 %).
TEST(RawSurvey, DerivedQcLimitsHoldForMonteCarloDraws) {
    const ToolModel model = io::load_model_file(test::source_path("models/iscwsa-mwd-rev5.yaml"));
    const SensorSigmas sg = sensor_sigmas(model);
    ASSERT_GT(sg.ab_xy, 0);
    ASSERT_GT(sg.ms_z, 0);
    std::mt19937_64 rng(20250101);
    std::normal_distribution<double> n01(0.0, 1.0);
    const int draws = 20000;
    const double p = 0.99730020393674, tol = 4 * std::sqrt(p * (1 - p) / draws);
    for (const auto& att : std::vector<std::array<double, 3>>{{1, 0, 0}, {45, 30, 120}, {90, 0, 45}, {90, 90, 200}}) {
        const double inc = att[0] * units::kDeg, azi = att[1] * units::kDeg, tf = att[2] * units::kDeg;
        const Vec3 g = reading(kGravity, inc, azi, tf), b = reading(kField, inc, azi, tf);
        const QcSpread q = qc_spread(g, b, sg);
        int in_g = 0, in_b = 0, in_dip = 0;
        for (int k = 0; k < draws; ++k) {
            Vec3 gm = g, bm = b;
            for (std::size_t i = 0; i < 3; ++i) {
                const bool z = i == 2;
                gm[i] = g[i] * (1 + (z ? sg.as_z : sg.as_xy) * n01(rng)) + (z ? sg.ab_z : sg.ab_xy) * n01(rng);
                bm[i] = b[i] * (1 + (z ? sg.ms_z : sg.ms_xy) * n01(rng)) + (z ? sg.mb_z : sg.mb_xy) * n01(rng);
            }
            const StationAttitude s = magnetic_attitude(gm, bm, 0.0);
            in_g += std::abs(s.gtotal - kG) <= 3 * q.g;
            in_b += std::abs(s.btotal - kB) <= 3 * q.b;
            in_dip += std::abs(s.dip - kDip) <= 3 * q.dip;
        }
        const std::string at = "inc " + std::to_string(att[0]) + " azi " + std::to_string(att[1]);
        EXPECT_NEAR(in_g / double(draws), p, tol) << at << " sigma_g " << q.g;
        EXPECT_NEAR(in_b / double(draws), p, tol) << at << " sigma_b " << q.b;
        EXPECT_NEAR(in_dip / double(draws), p, tol) << at << " sigma_dip " << q.dip;
    }
}

// Done-when Monte Carlo: a synthetic tool log of a known well, with the ISCWSA MWD Rev 5 sensor
// errors drawn as the model propagates them (every accelerometer/magnetometer term is
// systematic, propagation S: one draw per axis per well), recovered by magnetic_attitude and
// positioned by minimum curvature, scatters at TD as the engine predicts for the same model
// restricted to those terms (run_well on the exact survey).
// The TI1/TI2(/TI3) terms are the toolface-independent form of per-axis x/y errors: exact for
// the biases at any fixed toolface, the toolface average for the scale factors, so each draw
// holds one toolface (uniform) along the whole well (docs/error-model.md §2.5; ISCWSA Rev 4).
// Tolerances for N = 4000 draws, fixed seed: each sample variance / predicted variance within
// 4 standard errors sqrt(2/N) = ±0.089 of 1; the mean of d' C⁻¹ d (χ² with 3 degrees of
// freedom per draw) within 4 standard errors sqrt(6/N) = ±0.155 of 3.
TEST(RawSurvey, MonteCarloScatterMatchesEnginePrediction) {
    ToolModel model = io::load_model_file(test::source_path("models/iscwsa-mwd-rev5.yaml"));
    const SensorSigmas sg = sensor_sigmas(model);
    const std::vector<std::string> sensor{"ABXY-TI1S", "ABXY-TI2S", "ABZ",       "ASXY-TI1S", "ASXY-TI2S",
                                          "ASXY-TI3S", "ASZ",       "MBXY-TI1S", "MBXY-TI2S", "MBZ",
                                          "MSXY-TI1S", "MSXY-TI2S", "MSXY-TI3S", "MSZ"};
    std::vector<ErrorTerm> kept;
    for (const ErrorTerm& t : model.terms)
        if (std::find(sensor.begin(), sensor.end(), t.code) != sensor.end()) {
            ASSERT_EQ(t.propagation, Propagation::Systematic) << t.code;
            kept.push_back(t);
        }
    ASSERT_EQ(kept.size(), sensor.size());
    model.terms = kept;

    // Known well: build from 5 to 61 deg while turning from 30 to 58 deg (magnetic = true).
    Survey truth;
    truth.source = "synthetic";
    truth.azimuth_reference = AzimuthReference::True;
    for (int k = 0; k <= 14; ++k) {
        truth.md.push_back(100.0 * k);
        truth.inc.push_back((5.0 + 4.0 * k) * units::kDeg);
        truth.azi.push_back((30.0 + 2.0 * k) * units::kDeg);
    }
    RunSettings rs;
    rs.cli.btotal = kB;
    rs.cli.dip = kDip;
    rs.cli.declination = 0.0;
    rs.cli.gravity = kG;
    rs.ellipsoid = false;
    const WellResult res = run_well(WellTools(model), truth, rs);
    const Cov6& c = res.rows.back().cov;
    const Eigen::Matrix3d C = (Eigen::Matrix3d() << c.nn, c.ne, c.nv, c.ne, c.ee, c.ev, c.nv, c.ev, c.vv).finished();
    const Eigen::Matrix3d Ci = C.inverse();

    // Minimum curvature, independent of the engine: TD position of a survey (N, E, V).
    auto td = [](const std::vector<double>& md, const std::vector<double>& inc, const std::vector<double>& azi) {
        Eigen::Vector3d p = Eigen::Vector3d::Zero();
        for (std::size_t k = 1; k < md.size(); ++k) {
            const Eigen::Vector3d t1(std::sin(inc[k - 1]) * std::cos(azi[k - 1]),
                                     std::sin(inc[k - 1]) * std::sin(azi[k - 1]), std::cos(inc[k - 1]));
            const Eigen::Vector3d t2(std::sin(inc[k]) * std::cos(azi[k]), std::sin(inc[k]) * std::sin(azi[k]),
                                     std::cos(inc[k]));
            const double dl = std::acos(std::clamp(t1.dot(t2), -1.0, 1.0));
            const double rf = dl < 1e-9 ? 1.0 : 2.0 / dl * std::tan(dl / 2);
            p += (md[k] - md[k - 1]) / 2 * rf * (t1 + t2);
        }
        return p;
    };
    const Eigen::Vector3d p0 = td(truth.md, truth.inc, truth.azi);

    std::mt19937_64 rng(18181818);
    std::normal_distribution<double> n01(0.0, 1.0);
    std::uniform_real_distribution<double> tf_dist(0.0, 2 * units::kPi);
    const int draws = 4000;
    const std::size_t n = truth.size();
    std::vector<double> inc(n), azi(n);
    Eigen::Matrix3d S = Eigen::Matrix3d::Zero();
    double chi2 = 0;
    for (int d = 0; d < draws; ++d) {
        Vec3 ab{}, as{}, mb{}, ms{};
        for (std::size_t i = 0; i < 3; ++i) {
            const bool z = i == 2;
            ab[i] = (z ? sg.ab_z : sg.ab_xy) * n01(rng);
            as[i] = (z ? sg.as_z : sg.as_xy) * n01(rng);
            mb[i] = (z ? sg.mb_z : sg.mb_xy) * n01(rng);
            ms[i] = (z ? sg.ms_z : sg.ms_xy) * n01(rng);
        }
        const double tf = tf_dist(rng);
        for (std::size_t k = 0; k < n; ++k) {
            Vec3 g = reading(kGravity, truth.inc[k], truth.azi[k], tf), b = reading(kField, truth.inc[k], truth.azi[k], tf);
            for (std::size_t i = 0; i < 3; ++i) {
                g[i] = g[i] * (1 + as[i]) + ab[i];
                b[i] = b[i] * (1 + ms[i]) + mb[i];
            }
            const StationAttitude s = magnetic_attitude(g, b, 0.0);
            inc[k] = s.inc;
            azi[k] = s.azi;
        }
        const Eigen::Vector3d e = td(truth.md, inc, azi) - p0;
        S += e * e.transpose();
        chi2 += e.dot(Ci * e);
    }
    S /= draws;
    chi2 /= draws;
    const double tol_var = 4 * std::sqrt(2.0 / draws), tol_chi2 = 4 * std::sqrt(6.0 / draws);
    const char* axis[] = {"north", "east", "vertical"};
    for (int i = 0; i < 3; ++i)
        EXPECT_NEAR(S(i, i) / C(i, i), 1.0, tol_var)
            << axis[i] << ": sample sigma " << std::sqrt(S(i, i)) << " m, engine " << std::sqrt(C(i, i)) << " m";
    EXPECT_NEAR(chi2, 3.0, tol_chi2);
    std::printf("[ MC ] TD sigma N/E/V engine %.4f %.4f %.4f m, sample %.4f %.4f %.4f m, mean chi2 %.4f\n",
                std::sqrt(C(0, 0)), std::sqrt(C(1, 1)), std::sqrt(C(2, 2)), std::sqrt(S(0, 0)), std::sqrt(S(1, 1)),
                std::sqrt(S(2, 2)), chi2);
}

// Hand values of the first-order spread at a vertical station (g = (0,0,G), b = (Bh,0,Bv)):
// sigma_G² = ab_z² + (as_z G)²; sigma_B² = (Bh/B)² (mb_xy² + (ms_xy Bh)²) + (Bv/B)² (mb_z² + (ms_z Bv)²);
// dip = atan2(Bv, Bh) depends on bx and bz only: d dip/d bx = -Bv/B², d dip/d bz = Bh/B²,
// plus gx: d dip/d gx = Bh/(G B cos dip) = 1/G (gy and gz do not enter at first order).
TEST(RawSurvey, QcSpreadHandValuesAtVertical) {
    SensorSigmas s;
    s.ab_xy = 0.004;
    s.ab_z = 0.005;
    s.as_xy = 5e-4;
    s.as_z = 6e-4;
    s.mb_xy = 70;
    s.mb_z = 80;
    s.ms_xy = 0.0016;
    s.ms_z = 0.0017;
    const double bh = kB * std::cos(kDip), bv = kB * std::sin(kDip);
    const QcSpread q = qc_spread({0, 0, kG}, {bh, 0, bv}, s);
    EXPECT_NEAR(q.g, std::sqrt(0.005 * 0.005 + std::pow(6e-4 * kG, 2)), 1e-15);
    const double vbx = 70 * 70 + std::pow(0.0016 * bh, 2), vbz = 80 * 80 + std::pow(0.0017 * bv, 2);
    EXPECT_NEAR(q.b, std::sqrt(std::pow(bh / kB, 2) * vbx + std::pow(bv / kB, 2) * vbz), 1e-9);
    const double vgx = 0.004 * 0.004;
    const double vdip = std::pow(bv / (kB * kB), 2) * vbx + std::pow(bh / (kB * kB), 2) * vbz + vgx / (kG * kG);
    EXPECT_NEAR(q.dip, std::sqrt(vdip), 1e-12);
}

// ---- CLI ----
namespace {

std::string log_text(const std::vector<std::array<double, 4>>& stations, double axial_nt = 0) {
    // md, inc, azi, tf in deg; readings in g and nT, with an axial (bz) magnetometer offset.
    std::ostringstream s;
    s.precision(17);
    s << "md,gx_g,gy_g,gz_g,bx_nT,by_nT,bz_nT\n";
    for (const auto& st : stations) {
        const double inc = st[1] * units::kDeg, azi = st[2] * units::kDeg, tf = st[3] * units::kDeg;
        const Vec3 g = reading(kGravity, inc, azi, tf), b = reading(kField, inc, azi, tf);
        s << st[0] << ',' << g[0] / kG << ',' << g[1] / kG << ',' << g[2] / kG << ',' << b[0] << ',' << b[1]
          << ',' << b[2] + axial_nt << '\n';
    }
    return s.str();
}

std::vector<std::string> data_rows(const std::string& out) {
    std::vector<std::string> rows;
    std::istringstream in(out);
    std::string line;
    while (std::getline(in, line))
        if (!line.empty() && line[0] != '#') rows.push_back(line);
    return rows;
}

std::string last_line(const std::string& out) {
    if (out.empty() || out.back() != '\n') return "(no final newline)";
    const std::size_t at = out.rfind('\n', out.size() - 2);
    const std::size_t from = at == std::string::npos ? 0 : at + 1;
    return out.substr(from, out.size() - from - 1);
}

std::vector<std::string> fields(const std::string& row) {
    std::vector<std::string> f;
    std::stringstream ss(row);
    std::string x;
    while (std::getline(ss, x, ',')) f.push_back(x);
    return f;
}

} // namespace

// Hand-computed QC with a +400 nT axial magnetometer offset, B = 50000 nT, dip 60 deg,
// limits b = 300 nT, dip = 0.3 deg:
//  vertical (tool z down):  |b| = sqrt(B² + 2 B 400 sin 60° + 400²) = 50346.807 nT (fails B),
//                           dip = asin((B sin 60° + 400)/|b|) = 60.2276° (passes);
//  horizontal north:        |b| = sqrt((B cos 60° + 400)² + (B sin 60°)²) = 50201.195 nT (passes),
//                           dip = asin(B sin 60°/|b|) = 59.6046° (fails DIP);
//  horizontal east:         |b| = sqrt(B² + 400²) = 50001.600 nT, dip 59.9968° (both pass) while
//                           the azimuth is 90° - atan2(400, B cos 60°) = 89.0833°: the axial error
//                           is invisible to QC where it hurts the azimuth most.
TEST(RawSurveyCli, QcHandCases) {
    const std::string dir = test::temp_dir();
    test::write_file(dir + "/tool.csv", log_text({{{0, 0, 0, 0}}, {{30, 90, 0, 0}}, {{60, 90, 90, 0}}}, 400.0));
    const auto r = test::run_cli({"survey", dir + "/tool.csv", "--btotal", "50000", "--dip", "60", "--gravity",
                                  "9.80665", "--qc", "g=3mg,b=300nT,dip=0.3deg"});
    EXPECT_EQ(r.exit_code, 1) << r.err;
    EXPECT_NE(r.err.find("2 of 3 stations failed QC"), std::string::npos) << r.err;
    const auto rows = data_rows(r.out);
    ASSERT_EQ(rows.size(), 4u) << r.out;
    EXPECT_EQ(rows[0], "md,inc,azi_mag,gtf,mtf,gtotal_mps2,btotal_nT,dip,qc");
    const auto v = fields(rows[1]), h = fields(rows[2]), e = fields(rows[3]);
    EXPECT_NEAR(std::stod(v[6]), 50346.80740773319, 1e-6);
    EXPECT_NEAR(std::stod(v[7]), 60.22760501869048, 1e-9);
    EXPECT_EQ(v[8], "B");
    EXPECT_NEAR(std::stod(h[6]), 50201.19520489527, 1e-6);
    EXPECT_NEAR(std::stod(h[7]), 59.60463097202981, 1e-9);
    EXPECT_EQ(h[8], "DIP");
    EXPECT_NEAR(std::stod(e[6]), 50001.59997440082, 1e-6);
    EXPECT_NEAR(std::stod(e[7]), 59.996824650386166, 1e-9);
    EXPECT_NEAR(std::stod(e[2]), 90.0 - 0.9166542563852875, 1e-9);
    EXPECT_EQ(e[8], "ok");

    const auto rj = test::run_cli({"survey", dir + "/tool.csv", "--btotal", "50000", "--dip", "60", "--qc",
                                   "b=300nT,dip=0.3deg", "--reject"});
    EXPECT_EQ(rj.exit_code, 1);
    EXPECT_EQ(data_rows(rj.out).size(), 2u) << rj.out;
    // The counts close the table (the rows are written as they are read).
    EXPECT_EQ(last_line(r.out), "# stations: 3 read, 2 failed QC (flagged in the qc column)");
    EXPECT_EQ(last_line(rj.out),
              "# stations: 3 read, 2 failed QC and not written (--reject), 1 written");
    EXPECT_NE(rj.out.find("\n# rejected: stations that fail QC are not written"), std::string::npos)
        << rj.out;
    // Every station rejected: nothing to write is an error, and -o FILE is not created.
    const std::string out = dir + "/none.csv";
    const auto all = test::run_cli({"survey", dir + "/tool.csv", "--btotal", "50000", "--dip", "60",
                                    "--qc", "b=1nT", "--reject", "-o", out});
    EXPECT_EQ(all.exit_code, 2) << all.err;
    EXPECT_NE(all.err.find("every station failed QC"), std::string::npos) << all.err;
    EXPECT_NE(all.err.find("3 of 3 stations failed QC"), std::string::npos) << all.err;
    EXPECT_FALSE(std::filesystem::exists(out));
}

// --qc-from-model: the exact log passes (zero deviation), a 2000 nT axial offset fails B
// except at the horizontal east/west station.
TEST(RawSurveyCli, QcFromModel) {
    const std::string dir = test::temp_dir();
    const std::vector<std::array<double, 4>> st{{{0, 5, 10, 0}}, {{30, 45, 30, 120}}, {{60, 90, 90, 200}}};
    test::write_file(dir + "/ok.csv", log_text(st));
    test::write_file(dir + "/bad.csv", log_text(st, 2000.0));
    const std::vector<std::string> args{"--qc-from-model", "models/iscwsa-mwd-rev5.yaml", "--btotal", "50000",
                                        "--dip", "60", "--gravity", "9.80665"};
    auto with = [&](const std::string& file) {
        std::vector<std::string> a{"survey", file};
        a.insert(a.end(), args.begin(), args.end());
        return a;
    };
    const auto ok = test::run_cli(with(dir + "/ok.csv"));
    EXPECT_EQ(ok.exit_code, 0) << ok.err << ok.out;
    EXPECT_NE(ok.out.find("3 sigma at each station's attitude"), std::string::npos) << ok.out;
    const auto bad = test::run_cli(with(dir + "/bad.csv"));
    EXPECT_EQ(bad.exit_code, 1) << bad.err;
    const auto rows = data_rows(bad.out);
    ASSERT_EQ(rows.size(), 4u) << bad.out;
    EXPECT_NE(fields(rows[1]).back().find('B'), std::string::npos) << rows[1];
    EXPECT_NE(fields(rows[2]).back().find('B'), std::string::npos) << rows[2];
    // Horizontal east: the axial offset changes Btotal by only sqrt(B² + 2000²) - B ~ 40 nT,
    // inside the limit (docs/raw-survey.md §2, singularities): the blind spot of QC.
    EXPECT_EQ(fields(rows[3]).back(), "ok") << rows[3];
}

TEST(RawSurveyCli, BadInputIsLocated) {
    struct Case {
        std::string text, message;
    };
    const std::vector<Case> cases = {
        {"md,gx_g,gy_g,bx_nT,by_nT,bz_nT\n0,0,0,1,1,1\n", "<stdin>:1:1: header has no gz column"},
        {"md,gx_g,gy_g,gz_ft,bx_nT,by_nT,bz_nT\n", "<stdin>:1:14: column 'gz_ft': unknown unit suffix 'ft'"},
        {"md,gx,gy_g,gz_g\n", "<stdin>:1:4: column 'gx': no unit suffix"},
        {"md,gx_g,gy_g,gz_g,bx_nT,by_nT,bz_nT\n0,0,0,0,1,1,1\n",
         "<stdin>:2:3: |g| = 0: the accelerometer reads no gravity"},
        {"md,gx_g,gy_g,gz_g,bx_nT,by_nT,bz_nT\n0,0,nan,1,1,1,1\n", "<stdin>:2:5: nan is not a finite number"},
        {"md,gx_g,gy_g,gz_g,bx_nT,by_nT,bz_nT\n0,0,0,1,1,x1,1\n", "<stdin>:2:11: cannot parse \"x1\" as a number"},
    };
    for (const auto& c : cases) {
        const auto r = test::run_cli({"survey", "-"}, c.text);
        EXPECT_EQ(r.exit_code, 2) << c.text << r.err;
        EXPECT_NE(r.err.find(c.message), std::string::npos) << c.text << "\n" << r.err;
        EXPECT_TRUE(r.out.empty()) << r.out;
    }
}

// One pipe: the stations eou survey writes are the survey eou run reads (magnetic azimuths
// with the declination from --declination, so azi_true).
TEST(RawSurveyCli, PipesIntoRun) {
    const std::string dir = test::temp_dir();
    std::vector<std::array<double, 4>> st;
    for (int k = 0; k <= 20; ++k) st.push_back({30.0 * k, 3.0 * k, 40.0 + k, 10.0 * k});
    test::write_file(dir + "/tool.csv", "# well: synthetic\n" + log_text(st));
    const std::string cmd = "cd '" + std::string(EOU_SOURCE_DIR) + "' && '" + EOU_BINARY + "' survey '" + dir +
                            "/tool.csv' --declination 2 | '" + EOU_BINARY +
                            "' run --model models/iscwsa-mwd-rev5.yaml --survey - --btotal 50000 --dip 60 "
                            "--declination 2 > '" + dir + "/out.csv' 2> '" + dir + "/err.txt'";
    ASSERT_EQ(std::system(cmd.c_str()), 0) << test::read_file(dir + "/err.txt");
    // eou survey's own columns (gtf, mtf, gtotal_mps2, btotal_nT, dip, qc) are known to the
    // survey reader: no "not used" warning, and no warning at all for this clean well.
    const std::string err = test::read_file(dir + "/err.txt");
    EXPECT_EQ(err.find("not used"), std::string::npos) << err;
    EXPECT_EQ(err.find("warning"), std::string::npos) << err;
    const std::string out = test::read_file(dir + "/out.csv");
    EXPECT_NE(out.find("# well: synthetic"), std::string::npos) << out;
    const auto rows = data_rows(out);
    ASSERT_EQ(rows.size(), 22u) << out;
    const auto last = fields(rows.back());
    EXPECT_NEAR(std::stod(last[0]), 600.0, 1e-9);
    EXPECT_NEAR(std::stod(last[1]), 60.0, 1e-9);
    EXPECT_NEAR(std::stod(last[2]), 62.0, 1e-9); // 60 deg magnetic + 2 deg declination
}

// The pipe and the file give the same stations to eou run: every row and every header line
// but the survey's name are equal. eou survey's trailing counts line is a comment that the
// survey reader reads past (docs/cli.md, survey input: '#' lines anywhere).
TEST(RawSurveyCli, PipeIntoRunEqualsGoingThroughAFile) {
    const std::string dir = test::temp_dir();
    std::vector<std::array<double, 4>> st;
    for (int k = 0; k <= 40; ++k) st.push_back({30.0 * k, 2.0 * k, 40.0 + 2 * k, 13.0 * k});
    test::write_file(dir + "/tool.csv", "# well: synthetic\n" + log_text(st, 150.0));
    const std::string eou = "'" + std::string(EOU_BINARY) + "'";
    const std::string qc = " --declination 2 --btotal 50000 --dip 60 --qc b=300nT";
    const std::string run =
        " run --model models/iscwsa-mwd-rev5.yaml --btotal 50000 --dip 60 --declination 2";
    const std::string cd = "cd '" + std::string(EOU_SOURCE_DIR) + "' && ";
    const std::string pipe = cd + "set -o pipefail; " + eou + " survey '" + dir + "/tool.csv'" +
                             qc + " | " + eou + run + " --survey - > '" + dir + "/piped.csv' 2> '" +
                             dir + "/err.txt'";
    ASSERT_EQ(std::system(("bash -c \"" + pipe + "\"").c_str()), 0)
        << test::read_file(dir + "/err.txt");
    const auto s = test::run_cli({"survey", dir + "/tool.csv", "--declination", "2", "--btotal",
                                  "50000", "--dip", "60", "--qc", "b=300nT", "-o",
                                  dir + "/stations.csv"});
    ASSERT_EQ(s.exit_code, 0) << s.err;
    EXPECT_NE(test::read_file(dir + "/stations.csv").find("\n# stations: 41 read, 0 failed QC\n"),
              std::string::npos);
    const std::string file = cd + eou + run + " --survey '" + dir + "/stations.csv' > '" + dir +
                             "/through-file.csv'";
    ASSERT_EQ(std::system(file.c_str()), 0);
    std::string through_file = test::read_file(dir + "/through-file.csv");
    const std::string name = dir + "/stations.csv";
    const auto at = through_file.find(name);
    ASSERT_NE(at, std::string::npos) << through_file;
    through_file.replace(at, name.size(), "<stdin>");
    const std::string piped = test::read_file(dir + "/piped.csv");
    EXPECT_EQ(data_rows(piped).size(), 42u) << piped;
    EXPECT_EQ(piped, through_file);
}

// The counts close the table in every format: Markdown after the table, JSON "summary".
TEST(RawSurveyCli, CountsCloseEveryFormat) {
    const std::string log = log_text({{{0, 0, 0, 0}}, {{30, 10, 20, 0}}});
    const auto md = test::run_cli({"survey", "-", "--format", "md"}, log);
    ASSERT_EQ(md.exit_code, 0) << md.err;
    const std::string table_end = "| ok |\n\n- stations: 2 read, 0 failed QC\n";
    ASSERT_GE(md.out.size(), table_end.size());
    EXPECT_EQ(md.out.substr(md.out.size() - table_end.size()), table_end) << md.out;
    const auto js = test::run_cli({"survey", "-", "--format", "json"}, log);
    ASSERT_EQ(js.exit_code, 0) << js.err;
    const auto j = nlohmann::json::parse(js.out);
    EXPECT_EQ(j["rows"].size(), 2u);
    ASSERT_EQ(j["summary"].size(), 1u) << js.out;
    EXPECT_EQ(j["summary"][0], "stations: 2 read, 0 failed QC");
}

// A bad row after many good ones: the error names its line; -o FILE leaves no file (nor a
// temporary) behind; on stdout the rows already written stay, each one complete and equal to
// the start of the good log's rows, and the counts line is not written.
TEST(RawSurveyCli, BadRowAfterManyStations) {
    const std::string dir = test::temp_dir();
    std::vector<std::array<double, 4>> st;
    for (int k = 0; k < 3000; ++k) st.push_back({1.0 * k, 0.03 * k, 10.0 + 0.1 * k, 7.0 * k});
    const std::string good = log_text(st);
    const std::string bad = good + "3000,0.1,0.1,x,1,1,1\n"; // line 3002
    test::write_file(dir + "/bad.csv", bad);
    const auto f = test::run_cli({"survey", dir + "/bad.csv", "-o", dir + "/out.csv"});
    EXPECT_EQ(f.exit_code, 2) << f.err;
    EXPECT_NE(f.err.find(dir + "/bad.csv:3002:14: cannot parse \"x\" as a number"),
              std::string::npos)
        << f.err;
    std::size_t files = 0;
    for (const auto& e : std::filesystem::directory_iterator(dir))
        files += e.path().filename() != "bad.csv";
    EXPECT_EQ(files, 0u) << "partial output or temporary left behind";

    const auto out = test::run_cli({"survey", "-"}, bad);
    EXPECT_EQ(out.exit_code, 2) << out.err;
    EXPECT_NE(out.err.find("<stdin>:3002:14: cannot parse"), std::string::npos) << out.err;
    const auto whole = test::run_cli({"survey", "-"}, good);
    ASSERT_EQ(whole.exit_code, 0) << whole.err;
    ASSERT_FALSE(out.out.empty()) << "the rows before the bad line were held back";
    ASSERT_EQ(out.out.back(), '\n');
    EXPECT_EQ(whole.out.compare(0, out.out.size(), out.out), 0)
        << "not a prefix of the good log's output";
    EXPECT_EQ(out.out.find("# stations:"), std::string::npos);
    EXPECT_LT(data_rows(out.out).size(), data_rows(whole.out).size());
}
