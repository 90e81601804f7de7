// eou clearance: the ISCWSA standard clearance set (reference + offsets 01-06, through the CLI),
// the covariance between stations against re-propagation with the point inserted, closed forms
// (parallel vertical wells, crossing straight wells), shared global terms against Monte Carlo,
// pruning against full evaluation, bad inputs.
#include "eou/clearance.hpp"
#include "eou/io/compass_ipm.hpp"
#include "eou/io/ipm_yaml.hpp"
#include "eou/io/survey_csv.hpp"
#include "eou/io/table.hpp"
#include "eou/run.hpp"
#include "eou/sidetrack.hpp"
#include "eou/units.hpp"
#include "eou/well.hpp"
#include "test_util.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <random>
#include <sstream>

namespace {

using namespace eou;
using eou::test::CsvTable;
using eou::test::read_csv;
using eou::test::run_cli;
using eou::test::source_path;

constexpr double kDeg = units::kDeg;
const std::string kData = "tests/data/clearance/";

double cell(const CsvTable &t, std::size_t r, const std::string &col) {
    const int c = t.column(col);
    EXPECT_GE(c, 0) << col;
    return c < 0 ? 0.0 : std::stod(t.rows[r][static_cast<std::size_t>(c)]);
}

CsvTable parse_csv_text(const std::string &text) {
    const std::string path = eou::test::scratch_dir() + "clearance_out.csv";
    eou::test::write_file(path, text);
    return read_csv(path);
}

// Every row of the six workbook tables: |ΔSF| ≤ max(0.01, 0.5 % of SF), |ΔD| ≤ 6 mm.
// Also the PCRs: the reference's are the workbook's station values (listed to 4 decimals); the
// offset's differ by up to 0.04 % (offset 05) because the workbook interpolates the offset PCR
// linearly between the two neighbouring stations, while eou uses the covariance of the point as an
// inserted station (docs/clearance.md §6). The two rows the data README names as workbook
// noise in the offset PCR are checked to stay outliers.
TEST(ClearanceReferenceSet, SixOffsetsThroughTheCli) {
    const std::string model = source_path(kData + "iscwsa-mwd-rev4-clearance-set.yaml");
    int checked = 0;
    for (const std::string nn : {"01", "02", "03", "04", "05", "06"}) {
        const auto r =
            run_cli({"clearance", "--reference", source_path(kData + "surveys/reference-well.csv"),
                     "--offset", source_path(kData + "surveys/" + nn + "-well.csv"), "--model",
                     model, "--format", "csv"});
        ASSERT_LE(r.exit_code, 1) << r.err;
        const CsvTable got = parse_csv_text(r.out);
        const CsvTable want = read_csv(source_path(kData + "expected/" + nn + "-clearance.csv"));
        ASSERT_EQ(got.rows.size(), want.rows.size()) << nn;
        for (std::size_t i = 0; i < want.rows.size(); ++i) {
            const double md = cell(want, i, "ref_md");
            ASSERT_NEAR(cell(got, i, "ref_md"), md, 1e-9);
            const double sf = cell(want, i, "acr"), d = cell(want, i, "cc_dist_m");
            const double tol = std::max(0.01, 0.005 * std::abs(sf));
            EXPECT_NEAR(cell(got, i, "sf"), sf, tol) << nn << " MD " << md;
            EXPECT_NEAR(cell(got, i, "cc_distance"), d, 0.006) << nn << " MD " << md;
            EXPECT_NEAR(cell(got, i, "offset_md"), cell(want, i, "offset_md"), 0.05)
                << nn << " MD " << md;
            EXPECT_NEAR(cell(got, i, "ref_pcr"), cell(want, i, "ref_pcr_m"), 2e-4)
                << nn << " MD " << md;
            const double opcr = cell(want, i, "offset_pcr_m");
            const bool noise = (nn == "04" && md == 2640) || (nn == "05" && md == 1290);
            if (noise) {
                EXPECT_GT(std::abs(cell(got, i, "offset_pcr") - opcr), 5e-3)
                    << nn << " MD " << md << ": no longer a workbook outlier";
            } else {
                EXPECT_NEAR(cell(got, i, "offset_pcr"), opcr, 2e-4 + 4e-4 * opcr)
                    << nn << " MD " << md;
            }
            ++checked;
        }
    }
    EXPECT_EQ(checked, 600);
}

ToolModel model_from(const std::string &terms, bool rev5 = false) {
    const std::string text =
        std::string("ipm_format: 1\nmodel: {id: T, short_name: T, framework: ") +
        (rev5 ? "ISCWSA Rev5" : "ISCWSA Rev4") +
        "}\nparameters:\n  first_station_full_interval: false\nterms:\n" + terms;
    return io::load_ipm_yaml_string(text, "inline.yaml");
}

// Stations (md, inc deg, azi deg); straight or curved as given.
PreparedWell prepared(const ToolModel &m, const std::vector<std::array<double, 3>> &rows,
                      WellParameters p = {}) {
    Survey s;
    s.source = "inline.csv";
    for (const auto &r : rows) {
        s.md.push_back(r[0]);
        s.inc.push_back(r[1] * kDeg);
        s.azi.push_back(r[2] * kDeg);
        s.line.push_back(0);
    }
    return prepare_well(m, s, p, PositionMethod::MinimumCurvature);
}

PreparedWell prepared_file(const ToolModel &m, const std::string &rel) {
    std::ifstream none;
    const auto s = io::read_survey_csv_file(source_path(rel), none, {}).survey;
    return prepare_well(m, s, {}, PositionMethod::MinimumCurvature);
}

void expect_cov_near(const Cov6 &a, const Cov6 &b, double rel, const std::string &what) {
    const double scale = std::max({std::abs(b.nn), std::abs(b.ee), std::abs(b.vv), 1e-30});
    EXPECT_NEAR(a.nn, b.nn, rel * scale) << what;
    EXPECT_NEAR(a.ee, b.ee, rel * scale) << what;
    EXPECT_NEAR(a.vv, b.vv, rel * scale) << what;
    EXPECT_NEAR(a.ne, b.ne, rel * scale) << what;
    EXPECT_NEAR(a.nv, b.nv, rel * scale) << what;
    EXPECT_NEAR(a.ev, b.ev, rel * scale) << what;
}

// The O(terms) covariance between stations equals propagating the survey with the point
// inserted as a station, for Rev 4, Rev 5 (first-station rule, XCL terms) and a gyro model
// (which takes the re-propagation path).
TEST(ClearanceInterpolatedCovariance, EqualsInsertedStation) {
    for (const std::string m : {"models/iscwsa-mwd-rev4.yaml", "models/iscwsa-mwd-rev5.yaml",
                                "models/owsg-gyro-ns.yaml"}) {
        const ToolModel model = io::load_model_file(source_path(m));
        WellParameters p;
        p.latitude = 60 * kDeg;
        p.btotal = 50000;
        p.dip = 70 * kDeg;
        p.declination = 0;
        p.gravity = 9.80665;
        std::ifstream none;
        auto s =
            io::read_survey_csv_file(source_path(kData + "surveys/05-well.csv"), none, {}).survey;
        PreparedWell pw = prepare_well(model, s, p, PositionMethod::MinimumCurvature);
        TimeBase tb;
        tb.running_speed = 500;
        ClearanceWell w("05", model, std::move(pw), tb, {0, 0, 0}, 0.3);
        std::mt19937 rng(14);
        std::uniform_real_distribution<double> md(0.0, w.md(w.size() - 1));
        for (int i = 0; i < 25; ++i) {
            const PathPoint pt = w.point_at(md(rng));
            ASSERT_FALSE(pt.at_station);
            const Cov6 c = w.covariance(pt);
            expect_cov_near(c, w.covariance_by_insertion(pt), 1e-9,
                            m + " MD " + std::to_string(pt.md));
            // The pruning bound's assumption: σ between stations ≤ 2 × its block's stations.
            const auto blk = w.block(pt.segment / 32);
            EXPECT_LE(std::sqrt(c.nn + c.ee + c.vv), blk.sigma) << m << " MD " << pt.md;
        }
        // Points in the first two intervals and at stations.
        for (double x : {0.5, 15.0, 30.0, 45.0}) {
            const PathPoint pt = w.point_at(x);
            expect_cov_near(w.covariance(pt), w.covariance_by_insertion(pt), 1e-9,
                            m + " MD " + std::to_string(x));
        }
    }
}

const char *kXym34 =
    "  - {code: XYM3, weighting: XYM3, magnitude: 0.1, unit: deg, propagation: S}\n"
    "  - {code: XYM4, weighting: XYM4, magnitude: 0.1, unit: deg, propagation: S}\n";

std::vector<std::array<double, 3>> vertical(double top, double bottom, double step) {
    std::vector<std::array<double, 3>> r;
    for (double md = top; md <= bottom + 1e-9; md += step)
        r.push_back({md, 0, 0});
    return r;
}

// Two vertical wells 50 m apart (east). XYM3/XYM4 at vertical stations move the well by the
// singular vectors (1,0,0), (0,1,0) per metre (docs/error-model.md §2.4): the systematic sum
// telescopes to e_K = σ (D_K − (D_0 + D_1)/2), so PCR along east = σ·(D − 15 m) for stations
// every 30 m from 0, also at a point between the offset's stations (offset stations shifted
// by 10 m), where the inserted-station rule gives the same formula with D the point's MD.
TEST(ClearanceClosedForm, ParallelVerticalWells) {
    const ToolModel model = model_from(kXym34);
    ClearanceWell ref("ref", model, prepared(model, vertical(0, 900, 30)), {}, {0, 0, 0}, 0.3);
    auto off_rows = vertical(0, 910, 30);
    for (std::size_t k = 1; k < off_rows.size(); ++k)
        off_rows[k][0] = 10.0 + 30.0 * double(k - 1);
    off_rows.push_back({910, 0, 0});
    ClearanceWell off("off", model, prepared(model, off_rows), {}, {0, 50, 0}, 0.2);
    ClearanceOptions o;
    const auto pts = reference_points(ref, 0);
    std::vector<Cov6> rc;
    std::vector<std::vector<Vec3>> rg(pts.size());
    for (const auto &p : pts)
        rc.push_back(ref.covariance(p));
    const ClearancePair pair = evaluate_pair(ref, pts, rc, rg, off, o);
    ASSERT_EQ(pair.rows.size(), pts.size());
    const double sigma = 0.1 * kDeg;
    for (const auto &row : pair.rows) {
        const double D = row.ref_md;
        EXPECT_NEAR(row.distance, 50.0, 1e-9);
        EXPECT_NEAR(row.offset_md, D, 1e-9);
        EXPECT_NEAR(row.bearing, 90 * kDeg, 1e-12);
        const double pr = D >= 30 ? sigma * (D - 15.0) : sigma * D / 2.0 * (D > 0 ? 1.0 : 0.0);
        if (D >= 30) {
            EXPECT_NEAR(row.ref_pcr, pr, 1e-12) << D;
        }
        // Offset: D_0 = 0, D_1 = 10 -> σ (D − 5) beyond its first interval.
        if (D >= 10) {
            EXPECT_NEAR(row.offset_pcr, sigma * (D - 5.0), 1e-12) << D;
        }
        const double s = std::sqrt(row.ref_pcr * row.ref_pcr + row.offset_pcr * row.offset_pcr);
        EXPECT_NEAR(row.sf, (50.0 - 0.25 - 0.3) / (3.5 * std::sqrt(s * s + 0.25)), 1e-12);
        EXPECT_NEAR(row.masd, 3.5 * std::sqrt(s * s + 0.25) + 0.55, 1e-12);
        EXPECT_NEAR(row.separation, 50.0 - row.masd, 1e-12);
    }
}

// Reference vertical at the origin; offset straight at 45° heading east from (0, −500):
// r(a) = (0, a − 500, a), a = MD/√2. From (0, 0, z): a* = (500 + z)/2, D = |z − 500|/√2.
// Horizontal scan: a = z, D = |z − 500|. At z = 500 the wells cross: D = 0, SF finite < 0.
TEST(ClearanceClosedForm, CrossingStraightWells) {
    const ToolModel model = model_from(kXym34);
    ClearanceWell ref("ref", model, prepared(model, vertical(0, 1000, 10)), {}, {0, 0, 0}, 0.3);
    std::vector<std::array<double, 3>> orows;
    for (double md = 0; md <= 2000; md += 37)
        orows.push_back({md, 45, 90});
    ClearanceWell off("off", model, prepared(model, orows), {}, {0, -500, 0}, 0.2);
    const auto pts = reference_points(ref, 0);
    std::vector<Cov6> rc;
    std::vector<std::vector<Vec3>> rg(pts.size());
    for (const auto &p : pts)
        rc.push_back(ref.covariance(p));
    ClearanceOptions o;
    const ClearancePair p3 = evaluate_pair(ref, pts, rc, rg, off, o);
    ASSERT_EQ(p3.rows.size(), pts.size());
    for (const auto &row : p3.rows) {
        const double z = row.ref_tvd;
        EXPECT_NEAR(row.distance, std::abs(z - 500) / std::sqrt(2.0), 1e-9) << z;
        EXPECT_NEAR(row.offset_md, std::sqrt(2.0) * (500 + z) / 2, 1e-9) << z;
        EXPECT_TRUE(std::isfinite(row.sf));
        if (z == 500) {
            EXPECT_LT(row.distance, 1e-9);
            EXPECT_LT(row.sf, 0);
        }
    }
    EXPECT_EQ(p3.rows[p3.min_row].ref_md, 500);
    o.scan = ScanMode::Horizontal;
    const ClearancePair ph = evaluate_pair(ref, pts, rc, rg, off, o);
    ASSERT_EQ(ph.rows.size(), pts.size());
    for (const auto &row : ph.rows) {
        EXPECT_NEAR(row.distance, std::abs(row.ref_tvd - 500), 1e-9);
        EXPECT_NEAR(row.offset_tvd, row.ref_tvd, 1e-9);
    }
    // Normal plane of a vertical reference is the horizontal plane.
    o.scan = ScanMode::NormalPlane;
    const ClearancePair pn = evaluate_pair(ref, pts, rc, rg, off, o);
    ASSERT_EQ(pn.rows.size(), ph.rows.size());
    for (std::size_t i = 0; i < pn.rows.size(); ++i)
        EXPECT_NEAR(pn.rows[i].distance, ph.rows[i].distance, 1e-9);
}

// A constant inclination bias shared by both wells (one G term). Monte Carlo: perturb every
// inclination of both wells by the same draw (shared) or by independent draws, recompute the
// positions (balanced tangential, the linearisation the error model uses) and compare the
// variance of u·(Δr_off − Δr_ref) with σ_S² of --correlated and of the default.
TEST(ClearanceCorrelated, SharedGlobalTermAgainstMonteCarlo) {
    const std::string term = "  - {code: DI, formula: {inclination: \"1\"}, magnitude: 0.2, unit: "
                             "deg, propagation: G}\n";
    const ToolModel model = model_from(term);
    std::vector<std::array<double, 3>> a, b;
    for (double md = 0; md <= 1500; md += 30) {
        a.push_back({md, 30, 0});
        b.push_back({md, 40, 20});
    }
    ClearanceWell ref("ref", model, prepared(model, a), {}, {0, 0, 0}, 0.1);
    ClearanceWell off("off", model, prepared(model, b), {}, {0, 30, 0}, 0.1);
    const auto pts = reference_points(ref, 0);
    std::vector<Cov6> rc;
    std::vector<std::vector<Vec3>> rg(pts.size());
    for (std::size_t i = 0; i < pts.size(); ++i)
        rc.push_back(ref.covariance(pts[i], &rg[i]));
    ClearanceOptions oi, oc;
    oc.correlated = true;
    const ClearancePair pi = evaluate_pair(ref, pts, rc, rg, off, oi);
    const ClearancePair pc = evaluate_pair(ref, pts, rc, rg, off, oc);
    const std::size_t r = 40; // ref MD 1200
    const ClearanceRow &ri = pi.rows[r];
    const ClearanceRow &rcor = pc.rows[r];
    ASSERT_LT(rcor.sigma_s, 0.8 * ri.sigma_s); // the shared term largely cancels
    // Offset point: an offset station? Use the MD found, then recompute perturbed positions.
    const Vec3 u{(ri.offset_north - ri.ref_north) / ri.distance,
                 (ri.offset_east - ri.ref_east) / ri.distance,
                 (ri.offset_tvd - ri.ref_tvd) / ri.distance};
    auto position = [&](const std::vector<std::array<double, 3>> &rows, double dinc, double md,
                        Vec3 slot) {
        std::vector<double> m, inc, azi;
        for (const auto &x : rows) {
            if (x[0] > md + 1e-9)
                break;
            m.push_back(x[0]);
            inc.push_back(x[1] * kDeg + (m.size() > 1 ? dinc : 0.0)); // e_0 = 0: tie-on exact
            azi.push_back(x[2] * kDeg);
        }
        if (m.back() < md - 1e-9) { // the interpolated point as a station (same direction)
            m.push_back(md);
            inc.push_back(rows[m.size() - 1][1] * kDeg + dinc);
            azi.push_back(rows[m.size() - 1][2] * kDeg);
        }
        const Positions p = compute_positions(m, inc, azi, PositionMethod::BalancedTangential);
        return Vec3{slot[0] + p.north.back(), slot[1] + p.east.back(), slot[2] + p.tvd.back()};
    };
    const double sigma = 0.2 * kDeg;
    const Vec3 r0 = position(a, 0, ri.ref_md, {0, 0, 0});
    const Vec3 o0 = position(b, 0, ri.offset_md, {0, 30, 0});
    std::mt19937 rng(2019);
    std::normal_distribution<double> z(0, 1);
    double shared = 0, indep = 0;
    const int n = 20000;
    for (int i = 0; i < n; ++i) {
        const double e1 = sigma * z(rng), e2 = sigma * z(rng);
        const Vec3 rs = position(a, e1, ri.ref_md, {0, 0, 0});
        const Vec3 os = position(b, e1, ri.offset_md, {0, 30, 0});
        const Vec3 oi2 = position(b, e2, ri.offset_md, {0, 30, 0});
        double ds = 0, di = 0;
        for (int c = 0; c < 3; ++c) {
            ds += u[c] * ((os[c] - o0[c]) - (rs[c] - r0[c]));
            di += u[c] * ((oi2[c] - o0[c]) - (rs[c] - r0[c]));
        }
        shared += ds * ds;
        indep += di * di;
    }
    shared /= n;
    indep /= n;
    EXPECT_NEAR(std::sqrt(shared), rcor.sigma_s, 0.03 * ri.sigma_s);
    EXPECT_NEAR(std::sqrt(indep), ri.sigma_s, 0.03 * ri.sigma_s);
}

// Same rows, and the same summary, with and without pruning; far offsets are pruned.
TEST(ClearancePruning, PrunedEqualsUnpruned) {
    const ToolModel model =
        io::load_model_file(source_path(kData + "iscwsa-mwd-rev4-clearance-set.yaml"));
    ClearanceWell ref("ref", model, prepared_file(model, kData + "surveys/reference-well.csv"), {},
                      {0, 0, 0}, 0.9144);
    const auto pts = reference_points(ref, 10);
    std::vector<Cov6> rc;
    std::vector<std::vector<Vec3>> rg(pts.size());
    for (const auto &p : pts)
        rc.push_back(ref.covariance(p));
    ClearanceOptions on, off_o;
    on.sf_cutoff = off_o.sf_cutoff = 5.0;
    off_o.prune = false;
    int pruned = 0, rows = 0;
    for (double east : {10.0, 100.0, 300.0, 1000.0, 3000.0, 10000.0}) {
        for (const std::string nn : {"01", "04", "05"}) {
            ClearanceWell off(nn, model,
                              prepared_file(model, kData + "surveys/" + nn + "-well.csv"), {},
                              {0, east, 0}, 0.6096);
            const ClearancePair a = evaluate_pair(ref, pts, rc, rg, off, on);
            const ClearancePair b = evaluate_pair(ref, pts, rc, rg, off, off_o);
            EXPECT_FALSE(b.pruned);
            EXPECT_EQ(a.beyond_cutoff, b.beyond_cutoff) << nn << " " << east;
            ASSERT_EQ(a.rows.size(), b.rows.size()) << nn << " " << east;
            for (std::size_t i = 0; i < a.rows.size(); ++i)
                EXPECT_EQ(a.rows[i].sf, b.rows[i].sf);
            if (a.pruned) { // the full evaluation agrees that SF ≥ 5 everywhere
                EXPECT_TRUE(b.beyond_cutoff) << nn << " " << east;
            }
            if (!b.rows.empty()) {
                EXPECT_LE(a.sf_lower_bound, b.rows[b.min_row].sf);
                ++rows;
            }
            pruned += a.pruned;
        }
    }
    EXPECT_GE(pruned, 6);
    EXPECT_GE(rows, 3);
}

// --step adds points between reference stations; the stations keep their rows.
TEST(ClearanceStep, PointsBetweenStations) {
    const ToolModel model = model_from(kXym34);
    ClearanceWell ref("ref", model, prepared(model, vertical(0, 90, 30)), {}, {0, 0, 0}, 0.3);
    const auto pts = reference_points(ref, 10);
    std::vector<double> mds;
    for (const auto &p : pts)
        mds.push_back(p.md);
    EXPECT_EQ(mds, (std::vector<double>{0, 10, 20, 30, 40, 50, 60, 70, 80, 90}));
    EXPECT_TRUE(pts[3].at_station);
    EXPECT_FALSE(pts[4].at_station);
}

// --shard I/N: the rows of shards 1..3 concatenated are the rows of one run.
TEST(ClearanceCli, ShardsConcatenateToOneRun) {
    const std::vector<std::string> base = {
        "clearance",
        "--reference",
        source_path(kData + "surveys/reference-well.csv"),
        "--offset",
        source_path(kData + "surveys/0*-well.csv"),
        "--model",
        source_path(kData + "iscwsa-mwd-rev4-clearance-set.yaml")};
    auto rows = [](const std::string &out) {
        std::string r;
        std::istringstream in(out);
        for (std::string line; std::getline(in, line);)
            if (!line.empty() && line[0] != '#' && line.rfind("offset,", 0) != 0)
                r += line + "\n";
        return r;
    };
    const auto all = run_cli(base);
    ASSERT_LE(all.exit_code, 1) << all.err;
    std::string joined;
    for (const std::string s : {"1/3", "2/3", "3/3"}) {
        auto args = base;
        args.push_back("--shard");
        args.push_back(s);
        const auto r = run_cli(args);
        ASSERT_LE(r.exit_code, 1) << r.err;
        EXPECT_NE(r.out.find("# shard " + s + ": offsets"), std::string::npos);
        joined += rows(r.out);
    }
    EXPECT_EQ(joined, rows(all.out));
    EXPECT_EQ(std::count(joined.begin(), joined.end(), '\n'), 600);
    auto bad = base;
    bad.push_back("--shard");
    bad.push_back("4/3");
    EXPECT_EQ(run_cli(bad).exit_code, 2);
}

// eou clearance merge: the shards' CSV outputs, given in any order, make the bytes of one
// unsharded run in every format, with its exit status; 8 shards of 6 offsets include empty
// ones. Shards of different runs, a shard twice or a missing shard are rejected by name.
TEST(ClearanceCli, MergeOfShardsIsByteIdenticalToOneRun) {
    const std::string dir = eou::test::temp_dir();
    const std::vector<std::string> base = {
        "clearance",
        "--reference",
        source_path(kData + "surveys/reference-well.csv"),
        "--offset",
        source_path(kData + "surveys/0*-well.csv"),
        "--model",
        source_path(kData + "iscwsa-mwd-rev4-clearance-set.yaml"),
        "--policy",
        dir + "policy.txt"};
    // A threshold below stop: its rows also make exit 1.
    eou::test::write_file(dir + "policy.txt", "critical: 0.5\nstop: 1.0\ncaution: 1.5\n");
    const auto all = run_cli(base);
    ASSERT_LE(all.exit_code, 1) << all.err;
    auto shard = [&](const std::string &s, const std::vector<std::string> &extra) {
        auto args = base;
        args.insert(args.end(), extra.begin(), extra.end());
        const std::string path = dir + "shard-" + s.substr(0, s.find('/')) + "-" +
                                 s.substr(s.find('/') + 1) + (extra.empty() ? "" : "-x") + ".csv";
        args.insert(args.end(), {"--shard", s, "--output", path});
        const auto r = run_cli(args);
        EXPECT_LE(r.exit_code, 1) << r.err;
        return path;
    };
    const std::string s1 = shard("1/3", {}), s2 = shard("2/3", {}), s3 = shard("3/3", {});
    for (const std::string fmt : {"csv", "md", "json"}) {
        auto one = base;
        one.insert(one.end(), {"--format", fmt});
        const auto expected = run_cli(one);
        const auto merged = run_cli({"clearance", "merge", s3, s1, s2, "--format", fmt});
        EXPECT_EQ(merged.exit_code, all.exit_code) << merged.err;
        EXPECT_EQ(merged.out, expected.out) << fmt;
    }
    std::vector<std::string> eight = {"clearance", "merge"};
    for (int i = 1; i <= 8; ++i)
        eight.push_back(shard(std::to_string(i) + "/8", {}));
    const auto merged8 = run_cli(eight);
    EXPECT_EQ(merged8.exit_code, all.exit_code) << merged8.err;
    EXPECT_EQ(merged8.out, all.out);

    auto r = run_cli({"clearance", "merge", s1, s3});
    EXPECT_EQ(r.exit_code, 2);
    EXPECT_NE(r.err.find("missing shard 2/3"), std::string::npos) << r.err;
    r = run_cli({"clearance", "merge", s1, s2, s3, s2});
    EXPECT_EQ(r.exit_code, 2);
    EXPECT_NE(r.err.find("given twice"), std::string::npos) << r.err;
    const std::string other = shard("2/3", {"--k", "3"});
    r = run_cli({"clearance", "merge", s1, other, s3});
    EXPECT_EQ(r.exit_code, 2);
    EXPECT_NE(r.err.find(other), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("header line differs"), std::string::npos) << r.err;
    r = run_cli({"clearance", "merge", s1, eight[3], s3});
    EXPECT_EQ(r.exit_code, 2);
    EXPECT_NE(r.err.find("parts"), std::string::npos) << r.err;
    // An unsharded table is not a shard.
    eou::test::write_file(dir + "all.csv", all.out);
    r = run_cli({"clearance", "merge", dir + "all.csv"});
    EXPECT_EQ(r.exit_code, 2);
    EXPECT_NE(r.err.find("all.csv"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("shard"), std::string::npos) << r.err;
}

// A parent and its sidetrack kicked off at a parent station (docs/clearance.md §2.3). At the
// KOP the two wells are one point with one error: D = 0, and with the shared sources removed
// σ_S = 0, so SF = −(R_A + R_B + S_m)/(k σ_pa), finite. Below it, removing the shared sources
// gives a smaller σ_S and, where the holes are apart, a larger SF than the independent-well
// rule. The offset station of each row is the nearest one (brute force here).
TEST(ClearanceSidetrack, SharedSourcesRemovedAtStations) {
    const ToolModel a = io::load_model_file(source_path("tests/data/program/mc-tool-a.yaml"));
    const ToolModel b = io::load_model_file(source_path("tests/data/program/mc-tool-b.yaml"));
    auto tools = [](std::vector<std::pair<const ToolModel *, double>> legs) {
        WellTools t;
        t.program = true;
        for (auto &[m, to] : legs)
            t.legs.push_back({m, to, "", {}});
        return t;
    };
    constexpr double kInf = std::numeric_limits<double>::infinity();
    Survey parent, own;
    parent.source = "parent";
    own.source = "sidetrack";
    for (int k = 0; k <= 30; ++k) {
        parent.md.push_back(30.0 * k);
        parent.inc.push_back((10.0 + 1.6 * k) * kDeg);
        parent.azi.push_back((20.0 + 2.0 * k) * kDeg);
    }
    for (int k = 0; k <= 20; ++k) {
        own.md.push_back(460.0 + 30.0 * k);
        own.inc.push_back((50.0 - 0.8 * k) * kDeg);
        own.azi.push_back((75.0 - 3.0 * k) * kDeg);
    }
    const WellTools pt = tools({{&a, 300.0}, {&b, kInf}});
    const SidetrackWell side = make_sidetrack(parent, pt, 450.0, own, tools({{&a, kInf}}), {});
    ASSERT_FALSE(side.kop_interpolated);
    const std::size_t m = side.kop_index;
    RunSettings rs;
    const SharedWellPair pair(pt, parent, side.tools, side.survey, m, rs);
    ClearanceOptions o;
    const double ra = 0.1, rb = 0.108;
    const auto shared = shared_pair_rows(pair, {10, 20, 0}, ra, rb, true, o);
    const auto indep = shared_pair_rows(pair, {10, 20, 0}, ra, rb, false, o);
    ASSERT_EQ(shared.size(), parent.size() - m);
    ASSERT_EQ(indep.size(), shared.size());

    EXPECT_DOUBLE_EQ(shared[0].ref_md, 450.0);
    EXPECT_DOUBLE_EQ(shared[0].offset_md, 450.0);
    EXPECT_LT(shared[0].distance, 1e-9);
    EXPECT_LT(shared[0].sigma_s, 1e-6);
    EXPECT_NEAR(shared[0].sf, -(ra + rb + o.surface_margin) / (o.k * o.sigma_pa), 1e-9);
    EXPECT_GT(indep[0].sigma_s, 0.01); // the independent rule counts the KOP's error twice
    EXPECT_TRUE(std::isfinite(indep[0].sf));

    const auto &rows_b = pair.rows_b();
    std::size_t apart = 0;
    for (std::size_t i = 1; i < shared.size(); ++i) {
        const ClearanceRow &s = shared[i];
        const ClearanceRow &d = indep[i];
        EXPECT_TRUE(std::isfinite(s.sf) && std::isfinite(d.sf));
        // Nearest sidetrack station at or below the KOP.
        double best = std::numeric_limits<double>::infinity();
        double best_md = 0;
        for (std::size_t q = m; q < rows_b.size(); ++q) {
            const double dn = 10 + rows_b[q].north - s.ref_north;
            const double de = 20 + rows_b[q].east - s.ref_east;
            const double dv = rows_b[q].tvd - s.ref_tvd;
            const double dd = std::sqrt(dn * dn + de * de + dv * dv);
            if (dd < best) {
                best = dd;
                best_md = rows_b[q].md;
            }
        }
        EXPECT_DOUBLE_EQ(s.offset_md, best_md) << s.ref_md;
        EXPECT_NEAR(s.distance, best, 1e-9);
        EXPECT_DOUBLE_EQ(s.distance, d.distance);
        EXPECT_LT(s.sigma_s, d.sigma_s) << s.ref_md;
        if (s.distance > s.calc_hole + o.surface_margin) {
            ++apart;
            EXPECT_GT(s.sf, d.sf) << s.ref_md;
        }
    }
    EXPECT_GE(apart, 10u);
}

// The same through the CLI (--reference-program, --offset-program): a well and its sidetrack
// kicked off at a parent station (tests/data/clearance/sidetrack/README.md).
TEST(ClearanceSidetrack, ThroughTheCli) {
    const std::string dir = source_path(kData + "sidetrack/");
    const std::vector<std::string> base = {"clearance", "--reference-program",
                                           dir + "parent.program.yaml", "--offset-program",
                                           dir + "st1.program.yaml"};
    auto correlated_args = base;
    correlated_args.push_back("--correlated");
    auto independent_args = base;
    independent_args.push_back("--independent");
    const auto corr = run_cli(correlated_args);
    const auto indep = run_cli(independent_args);
    // SF < 1 at the kick-off: exit 1.
    ASSERT_EQ(corr.exit_code, 1) << corr.err;
    ASSERT_EQ(indep.exit_code, 1) << indep.err;
    EXPECT_NE(corr.out.find("sigma combination: shared sources removed"), std::string::npos);
    const CsvTable c = parse_csv_text(corr.out);
    const CsvTable d = parse_csv_text(indep.out);
    ASSERT_GT(c.rows.size(), 20u);
    ASSERT_EQ(c.rows.size(), d.rows.size());
    EXPECT_DOUBLE_EQ(cell(c, 0, "ref_md"), 2010.0);
    EXPECT_DOUBLE_EQ(cell(c, 0, "cc_distance"), 0.0);
    const double hole = (12.25 + 8.5) * 0.0254 / 2;
    EXPECT_NEAR(cell(c, 0, "calc_hole"), hole, 1e-9);
    EXPECT_NEAR(cell(c, 0, "sf"), -(hole + 0.3) / (3.5 * 0.5), 1e-9);
    EXPECT_LT(cell(d, 0, "sf"), 0.0);
    EXPECT_GT(cell(d, 0, "sf"), cell(c, 0, "sf")); // larger spread, so closer to 0
    std::size_t apart = 0;
    for (std::size_t i = 1; i < c.rows.size(); ++i) {
        EXPECT_DOUBLE_EQ(cell(c, i, "cc_distance"), cell(d, i, "cc_distance"));
        if (cell(c, i, "cc_distance") > hole + 0.3) {
            ++apart;
            EXPECT_GT(cell(c, i, "sf"), cell(d, i, "sf")) << cell(c, i, "ref_md");
        }
    }
    EXPECT_GT(apart, 20u);
    // The offset must be a sidetrack of the reference.
    const auto r = run_cli({"clearance", "--reference-program", dir + "st1.program.yaml",
                            "--offset-program", dir + "parent.program.yaml"});
    EXPECT_EQ(r.exit_code, 2);
    EXPECT_NE(r.err.find("parent.program.yaml"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("not a sidetrack"), std::string::npos) << r.err;
}

std::string write_survey(const std::string &name, const std::string &meta,
                         const std::string &rows) {
    const std::string path = eou::test::scratch_dir() + name;
    eou::test::write_file(path, meta + "md,inc,azi\n" + rows);
    return path;
}

// Deepest common point (docs/clearance.md §2.3), closed form: a vertical parent and XYM3/XYM4
// (0.1°, systematic). Tied on at the KOP D_0 = 900 m with zero covariance, a vertical well
// moves by the singular vectors per metre and the sum telescopes (as in
// ClearanceClosedForm.ParallelVerticalWells) to e_K = σ (D_K − (D_0 + D_1)/2) north and east,
// D_1 = 930 m: C_nn = C_ee = σ² (D − 915 m)² at the parent's vertical stations below the KOP,
// zero at the KOP itself, whatever the 900 m above it contributed in the full run. The KOP row
// is one point of both wells: D = 0, σ_S = 0, SF = −(R_A + R_B + S_m)/(k σ_pa).
TEST(ClearanceSidetrack, DeepestCommonPointClosedForm) {
    const ToolModel model = model_from(kXym34);
    Survey parent, own;
    parent.source = "parent";
    own.source = "sidetrack";
    for (double md = 0; md <= 1200 + 1e-9; md += 30) {
        parent.md.push_back(md);
        parent.inc.push_back(0.0);
        parent.azi.push_back(0.0);
    }
    for (int k = 1; k <= 10; ++k) {
        own.md.push_back(900.0 + 30.0 * k);
        own.inc.push_back(3.0 * k * kDeg);
        own.azi.push_back(90.0 * kDeg);
    }
    const WellTools tools(model);
    const SidetrackWell side = make_sidetrack(parent, tools, 900.0, own, tools, {});
    const KickOffPair kp = deepest_common_point(tools, parent, side, RunSettings{});
    ASSERT_EQ(kp.rows_a.size(), 11u); // the KOP and 930..1200
    ASSERT_EQ(kp.rows_b.size(), 11u);
    const double sigma = 0.1 * kDeg;
    const WellResult full = run_well(tools, parent, RunSettings{});
    for (std::size_t j = 0; j < kp.rows_a.size(); ++j) {
        const StationRow &r = kp.rows_a[j];
        const double md = 900.0 + 30.0 * double(j);
        ASSERT_DOUBLE_EQ(r.md, md);
        const double want = j == 0 ? 0.0 : std::pow(sigma * (md - 915.0), 2);
        EXPECT_NEAR(r.cov.nn, want, 1e-15 + 1e-12 * want) << md;
        EXPECT_NEAR(r.cov.ee, want, 1e-15 + 1e-12 * want) << md;
        EXPECT_NEAR(r.cov.vv, 0.0, 1e-15) << md;
        EXPECT_NEAR(r.cov.ne, 0.0, 1e-15) << md;
        // Positions are the full well's.
        EXPECT_EQ(r.tvd, full.rows[30 + j].tvd) << md;
        EXPECT_EQ(r.north, full.rows[30 + j].north) << md;
    }
    EXPECT_EQ(kp.rows_b[0].cov.nn, 0.0);
    EXPECT_EQ(kp.rows_b[0].cov.ee, 0.0);
    EXPECT_GT(full.rows[30].cov.nn, 1e-3); // the run from the surface has 900 m of error there
    ClearanceOptions o;
    const double ra = 0.4572, rb = 0.3048;
    const auto rows = station_pair_rows(kp.rows_a, 0, kp.rows_b, 0, {0, 0, 0}, ra, rb, {}, o);
    ASSERT_EQ(rows.size(), 11u);
    EXPECT_EQ(rows[0].distance, 0.0);
    EXPECT_EQ(rows[0].sigma_s, 0.0);
    EXPECT_NEAR(rows[0].sf, -(ra + rb + o.surface_margin) / (o.k * o.sigma_pa), 1e-12);
    for (std::size_t i = 1; i < rows.size(); ++i) {
        // The reference is vertical: its PCR is the horizontal part of u times σ (D − 915).
        const double dh = std::hypot(rows[i].offset_north - rows[i].ref_north,
                                     rows[i].offset_east - rows[i].ref_east);
        const double want = sigma * (rows[i].ref_md - 915.0) * dh / rows[i].distance;
        EXPECT_NEAR(rows[i].ref_pcr, want, 1e-12) << rows[i].ref_md;
        EXPECT_GT(rows[i].distance, 0.0);
    }
}

// A KOP between two parent stations: the first row is the KOP itself (the point of the
// parent's arc), both covariances zero there; below it each well's covariance is that of a
// one-well run of the hand-built survey "KOP, then the well's stations below it" tied on at the
// KOP with zero covariance (Rev 4 clearance-set model; exact up to rounding).
TEST(ClearanceSidetrack, DeepestCommonPointAtAnInterpolatedKop) {
    const ToolModel model =
        io::load_model_file(source_path(kData + "iscwsa-mwd-rev4-clearance-set.yaml"));
    std::ifstream none;
    const Survey parent =
        io::read_survey_csv_file(source_path(kData + "surveys/reference-well.csv"), none, {})
            .survey;
    const Survey own =
        io::read_survey_csv_file(source_path(kData + "programs/sidetrack.csv"), none, {}).survey;
    const WellTools tools(model);
    const double kop = 1005.0; // between the parent stations 990 and 1020 (building there)
    const SidetrackWell side = make_sidetrack(parent, tools, kop, own, tools, {});
    ASSERT_TRUE(side.kop_interpolated);
    const KickOffPair kp = deepest_common_point(tools, parent, side, RunSettings{});
    ASSERT_EQ(kp.rows_a[0].md, kop);
    ASSERT_EQ(kp.rows_b[0].md, kop);
    EXPECT_EQ(kp.rows_a[0].north, kp.rows_b[0].north);
    EXPECT_EQ(kp.rows_a[0].tvd, kp.rows_b[0].tvd);
    EXPECT_EQ(kp.rows_a[1].md, 1020.0);
    EXPECT_EQ(kp.rows_b[1].md, 1020.0); // the sidetrack's own station 1020 is below 1005
    auto by_hand = [&](const Survey &s) {
        Survey h;
        h.source = "by-hand";
        h.params = s.params;
        h.params.fill_from(parent.params); // the sidetrack's well parameters are its parent's
        h.azimuth_reference = s.azimuth_reference;
        h.md.push_back(kop);
        h.inc.push_back(side.survey.inc[side.kop_index]);
        h.azi.push_back(side.survey.azi[side.kop_index]);
        for (std::size_t j = 0; j < s.size(); ++j)
            if (s.md[j] > kop) {
                h.md.push_back(s.md[j]);
                h.inc.push_back(s.inc[j]);
                h.azi.push_back(s.azi[j]);
            }
        WellTools t(model);
        t.tie_on.tvd = kp.rows_b[0].tvd;
        return run_well(t, h, RunSettings{});
    };
    const WellResult ha = by_hand(parent), hb = by_hand(own);
    ASSERT_EQ(ha.rows.size(), kp.rows_a.size());
    ASSERT_EQ(hb.rows.size(), kp.rows_b.size());
    for (const auto &[got, want] :
         {std::pair{&kp.rows_a, &ha.rows}, std::pair{&kp.rows_b, &hb.rows}})
        for (std::size_t j = 0; j < want->size(); ++j) {
            EXPECT_EQ((*got)[j].md, (*want)[j].md);
            expect_cov_near((*got)[j].cov, (*want)[j].cov, 1e-12,
                            "MD " + std::to_string((*want)[j].md));
            EXPECT_NEAR((*got)[j].tvd, (*want)[j].tvd, 1e-9);
        }
    EXPECT_EQ(kp.rows_a[0].cov.nn, 0.0);
    EXPECT_GT(kp.rows_a.back().cov.nn + kp.rows_a.back().cov.ee, 1.0);
}

// The standard set's held-back sidetrack as it will be run (tests/data/clearance/README.md):
// `--reference reference.program.yaml --offset sidetrack.program.yaml` (kick-off at 900 m).
// The default is the deepest common point; its PCRs are those `eou run` gives the hand-built
// surveys "900 m, then the well's stations below it" (tied on at 900 m with zero covariance),
// to the printed digits. Same rows as --reference-program/--offset-program; --independent and
// --correlated are named in the header and give other σ_S.
TEST(ClearanceSidetrack, HeldBackCaseThroughTheCli) {
    const std::string dir = source_path(kData + "programs/");
    const std::string model = source_path(kData + "iscwsa-mwd-rev4-clearance-set.yaml");
    const auto r = run_cli({"clearance", "--reference", dir + "reference.program.yaml", "--offset",
                            dir + "sidetrack.program.yaml"});
    ASSERT_EQ(r.exit_code, 1) << r.err; // the KOP row: D = 0
    EXPECT_NE(r.out.find("sigma combination: deepest common point"), std::string::npos) << r.out;
    const auto old = run_cli({"clearance", "--reference-program", dir + "reference.program.yaml",
                              "--offset-program", dir + "sidetrack.program.yaml"});
    ASSERT_EQ(old.exit_code, 1) << old.err;
    auto rows_of = [](const std::string &text) {
        std::string out;
        std::istringstream in(text);
        for (std::string line; std::getline(in, line);)
            if (!line.empty() && line[0] != '#' && line.find(".yaml,") != std::string::npos)
                out += line.substr(line.find(".yaml,")) + "\n";
        return out;
    };
    EXPECT_EQ(rows_of(r.out), rows_of(old.out));
    // --model: accepted as the programs' own model (same hash), refused otherwise.
    const auto same = run_cli({"clearance", "--reference", dir + "reference.program.yaml",
                               "--offset", dir + "sidetrack.program.yaml", "--model", model});
    EXPECT_EQ(same.exit_code, 1) << same.err;
    EXPECT_EQ(same.out, r.out);
    const auto other = run_cli({"clearance", "--reference", dir + "reference.program.yaml",
                                "--offset", dir + "sidetrack.program.yaml", "--model",
                                source_path("models/iscwsa-mwd-rev5.yaml")});
    EXPECT_EQ(other.exit_code, 2);
    EXPECT_NE(other.err.find("reference.program.yaml:"), std::string::npos) << other.err;
    EXPECT_NE(other.err.find("different model hash"), std::string::npos) << other.err;
    const CsvTable t = parse_csv_text(r.out);
    ASSERT_GT(t.rows.size(), 40u);
    EXPECT_EQ(cell(t, 0, "ref_md"), 900.0);
    EXPECT_EQ(cell(t, 0, "offset_md"), 900.0);
    EXPECT_EQ(cell(t, 0, "cc_distance"), 0.0);
    EXPECT_EQ(cell(t, 0, "ref_pcr"), 0.0);
    EXPECT_EQ(cell(t, 0, "offset_pcr"), 0.0);
    const double hole = (36 + 24) * 0.0254 / 2;
    EXPECT_NEAR(cell(t, 0, "sf"), -(hole + 0.3) / (3.5 * 0.5), 1e-9);

    // eou run on the hand-built surveys from the KOP.
    const std::string params =
        "# azimuth_reference: grid\n# convergence_deg: 0\n# declination_deg: "
        "0\n# dip_deg: 70\n# btotal_nt: 50000\n# gravity_mps2: 9.80665\n# "
        "latitude_deg: 60\n";
    auto from_kop = [&](const std::string &name, const std::string &src) {
        std::ifstream none;
        const Survey s = io::read_survey_csv_file(src, none, {}).survey;
        std::string body = "900,0,0\n";
        for (std::size_t j = 0; j < s.size(); ++j)
            if (s.md[j] > 900)
                body += io::number_text(s.md[j], 12) + "," + io::number_text(s.inc[j] / kDeg, 12) +
                        "," + io::number_text(s.azi[j] / kDeg, 12) + "\n";
        const std::string path = write_survey(name, params, body);
        const auto run = run_cli({"run", "--model", model, "--survey", path, "--format", "csv"});
        EXPECT_EQ(run.exit_code, 0) << run.err;
        return parse_csv_text(run.out);
    };
    const CsvTable ha =
        from_kop("ref-from-kop.csv", source_path(kData + "surveys/reference-well.csv"));
    const CsvTable hb = from_kop("st-from-kop.csv", dir + "sidetrack.csv");
    auto find_md = [&](const CsvTable &h, double md) {
        for (std::size_t j = 0; j < h.rows.size(); ++j)
            if (std::abs(cell(h, j, "md") - md) < 1e-9)
                return j;
        ADD_FAILURE() << "MD " << md << " not in the run from the KOP";
        return std::size_t{0};
    };
    auto pcr = [&](const CsvTable &h, std::size_t j, const double u[3]) {
        const double c[3][3] = {{cell(h, j, "cov_nn"), cell(h, j, "cov_ne"), cell(h, j, "cov_nv")},
                                {cell(h, j, "cov_ne"), cell(h, j, "cov_ee"), cell(h, j, "cov_ev")},
                                {cell(h, j, "cov_nv"), cell(h, j, "cov_ev"), cell(h, j, "cov_vv")}};
        double q = 0;
        for (int a = 0; a < 3; ++a)
            for (int b = 0; b < 3; ++b)
                q += u[a] * c[a][b] * u[b];
        return std::sqrt(std::max(0.0, q));
    };
    // The reference points are stations: their PCR is the run's from the KOP.
    std::size_t checked = 0;
    for (std::size_t i = 1; i < t.rows.size(); ++i) {
        double u[3] = {cell(t, i, "offset_north") - cell(t, i, "ref_north"),
                       cell(t, i, "offset_east") - cell(t, i, "ref_east"),
                       cell(t, i, "offset_tvd") - cell(t, i, "ref_tvd")};
        const double d = std::sqrt(u[0] * u[0] + u[1] * u[1] + u[2] * u[2]);
        if (d < 1.0)
            continue; // u from printed positions is too coarse this close
        for (double &x : u)
            x /= d;
        const double ra = pcr(ha, find_md(ha, cell(t, i, "ref_md")), u);
        EXPECT_NEAR(cell(t, i, "ref_pcr"), ra, 1e-6 + 1e-6 * ra) << cell(t, i, "ref_md");
        ++checked;
    }
    EXPECT_GT(checked, 30u);
    // The definition itself: below the KOP each well is a well tied on at the KOP with zero
    // covariance, so `eou clearance` of the two surveys from the KOP as ordinary wells (slot at
    // the KOP; the closest offset point interpolated between stations and its covariance there,
    // as for every offset) gives the same rows, digit for digit.
    auto slotted = [&](const std::string &name, const std::string &hole) {
        const std::string path = eou::test::scratch_dir() + "slotted-" + name;
        eou::test::write_file(path, "# slot_north_m: 0\n# slot_east_m: 0\n# hole_diameter: " +
                                        hole + "\n" +
                                        eou::test::read_file(eou::test::scratch_dir() + name));
        return path;
    };
    const auto plain = run_cli({"clearance", "--reference", slotted("ref-from-kop.csv", "36in"),
                                "--offset", slotted("st-from-kop.csv", "24in"), "--model", model});
    ASSERT_EQ(plain.exit_code, 1) << plain.err;
    const CsvTable tp = parse_csv_text(plain.out);
    ASSERT_EQ(tp.rows.size(), t.rows.size());
    for (std::size_t i = 0; i < t.rows.size(); ++i)
        for (std::size_t c = 1; c < t.rows[i].size(); ++c)
            EXPECT_EQ(t.rows[i][c], tp.rows[i][c]) << "row " << i << " column " << t.columns[c];
    // Between stations: most offset points are interpolated, not stations.
    std::size_t between = 0;
    for (std::size_t i = 1; i < t.rows.size(); ++i)
        between += std::abs(cell(t, i, "offset_md") - std::round(cell(t, i, "offset_md") / 30) * 30) > 1e-6;
    EXPECT_GT(between, 30u);

    // The other combinations, named in the header; both count the 900 m above the KOP.
    auto args = std::vector<std::string>{"clearance", "--reference", dir + "reference.program.yaml",
                                         "--offset", dir + "sidetrack.program.yaml"};
    auto with = [&](const char *flag) {
        auto a = args;
        a.push_back(flag);
        return run_cli(a);
    };
    const auto ind = with("--independent"), cor = with("--correlated");
    ASSERT_EQ(ind.exit_code, 1) << ind.err;
    ASSERT_EQ(cor.exit_code, 1) << cor.err;
    EXPECT_NE(ind.out.find("sigma combination: independent wells"), std::string::npos);
    EXPECT_NE(cor.out.find("sigma combination: shared sources removed"), std::string::npos);
    const CsvTable ti = parse_csv_text(ind.out);
    ASSERT_EQ(ti.rows.size(), t.rows.size());
    for (std::size_t i = 1; i < t.rows.size(); ++i)
        EXPECT_LT(cell(t, i, "ref_pcr"), cell(ti, i, "ref_pcr")) << cell(t, i, "ref_md");
    auto both = args;
    both.push_back("--independent");
    both.push_back("--correlated");
    EXPECT_EQ(run_cli(both).exit_code, 2);
}

// A program reference gives the CSV reference's rows for offsets 01–06 (its survey, its one
// leg's model for every well), alone or mixed with the sidetrack program in one run; a
// sidetrack of another well and a program that is not a sidetrack are refused by name.
TEST(ClearanceSidetrack, ProgramReferenceWithSurveyOffsets) {
    const std::string dir = source_path(kData + "programs/");
    const std::string model = source_path(kData + "iscwsa-mwd-rev4-clearance-set.yaml");
    const std::string glob = source_path(kData + "surveys/0*-well.csv");
    auto rows_of = [](const std::string &text) {
        std::string out;
        std::istringstream in(text);
        for (std::string line; std::getline(in, line);)
            if (!line.empty() && line[0] != '#' && line.rfind("offset,", 0) != 0)
                out += line + "\n";
        return out;
    };
    const auto csv =
        run_cli({"clearance", "--reference", source_path(kData + "surveys/reference-well.csv"),
                 "--offset", glob, "--model", model});
    const auto prog =
        run_cli({"clearance", "--reference", dir + "reference.program.yaml", "--offset", glob});
    ASSERT_LE(csv.exit_code, 1) << csv.err;
    ASSERT_EQ(prog.exit_code, csv.exit_code) << prog.err;
    ASSERT_GT(rows_of(csv.out).size(), 1000u);
    EXPECT_EQ(rows_of(prog.out), rows_of(csv.out));
    EXPECT_NE(prog.out.find("reference: " + dir + "reference.program.yaml (program; survey"),
              std::string::npos)
        << prog.out;
    // Mixed: the six surveys and the sidetrack in one run, rows in the offsets' order.
    const auto mixed = run_cli({"clearance", "--reference", dir + "reference.program.yaml",
                                "--offset", glob, "--offset", dir + "sidetrack.program.yaml"});
    const auto side = run_cli({"clearance", "--reference", dir + "reference.program.yaml",
                               "--offset", dir + "sidetrack.program.yaml"});
    ASSERT_EQ(mixed.exit_code, 1) << mixed.err;
    EXPECT_EQ(rows_of(mixed.out), rows_of(prog.out) + rows_of(side.out));
    EXPECT_NE(mixed.out.find("sigma combination (sidetrack " + dir +
                             "sidetrack.program.yaml): deepest common point"),
              std::string::npos)
        << mixed.out;
    // Folders that also hold the reference or a program's survey: those are left out, with a
    // warning naming them.
    const auto folder = run_cli({"clearance", "--reference", dir + "reference.program.yaml",
                                 "--offset", source_path(kData + "surveys")});
    EXPECT_EQ(rows_of(folder.out), rows_of(prog.out));
    EXPECT_NE(folder.err.find("reference-well.csv: the reference itself, left out"),
              std::string::npos)
        << folder.err;
    const auto own = run_cli({"clearance", "--reference", dir + "reference.program.yaml",
                              "--offset", source_path(kData + "programs")});
    EXPECT_EQ(own.exit_code, 1) << own.err;
    EXPECT_EQ(rows_of(own.out), rows_of(side.out));
    EXPECT_NE(own.err.find("sidetrack.csv: the survey of a program given, left out"),
              std::string::npos)
        << own.err;
    // A sidetrack of another well, a program that is not a sidetrack, a CSV reference.
    const std::string other = eou::test::scratch_dir() + "other.program.yaml";
    eou::test::write_file(
        other, "program_format: 1\nsurvey: " + source_path(kData + "surveys/01-well.csv") +
                   "\nlegs:\n  - {model: " + model + ", to_md: end}\n");
    const std::string st_other = eou::test::scratch_dir() + "st-other.program.yaml";
    eou::test::write_file(st_other, "program_format: 1\nparent: other.program.yaml\nkop_md: 900\n"
                                    "survey: " +
                                        dir + "sidetrack.csv\nlegs:\n  - {model: " + model +
                                        ", to_md: end}\n");
    auto r =
        run_cli({"clearance", "--reference", dir + "reference.program.yaml", "--offset", st_other});
    EXPECT_EQ(r.exit_code, 2);
    EXPECT_NE(r.err.find("st-other.program.yaml:2:"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("not of the reference"), std::string::npos) << r.err;
    r = run_cli({"clearance", "--reference", dir + "reference.program.yaml", "--offset", other});
    EXPECT_EQ(r.exit_code, 2);
    EXPECT_NE(r.err.find("not a sidetrack"), std::string::npos) << r.err;
    r = run_cli({"clearance", "--reference", source_path(kData + "surveys/reference-well.csv"),
                 "--offset", dir + "sidetrack.program.yaml", "--model", model});
    EXPECT_EQ(r.exit_code, 2);
    EXPECT_NE(r.err.find("not of the reference"), std::string::npos) << r.err;
}

TEST(ClearanceCli, BadInputsNameTheFile) {
    const std::string model = source_path("models/iscwsa-mwd-rev4.yaml");
    const std::string params = "# dip_deg: 70\n# btotal_nt: 50000\n# declination_deg: 0\n";
    const std::string ref = write_survey(
        "ref.csv", params + "# slot_north_m: 0\n# slot_east_m: 0\n# hole_diameter: 12.25in\n",
        "0,0,0\n500,10,0\n1000,20,0\n");
    const std::string same = write_survey(
        "same.csv", params + "# slot_north_m: 0\n# slot_east_m: 0\n# hole_diameter: 12.25in\n",
        "0,0,0\n500,10,0\n1000,20,0\n");
    const std::string deep = write_survey(
        "deep.csv", params + "# slot_north_m: 0\n# slot_east_m: 50\n# hole_diameter: 8.5in\n",
        "2000,0,0\n2500,10,0\n");
    const std::string noslot =
        write_survey("noslot.csv", params + "# hole_diameter: 8.5in\n", "0,0,0\n500,10,0\n");
    const std::string nohole = write_survey(
        "nohole.csv", params + "# slot_north_m: 0\n# slot_east_m: 20\n", "0,0,0\n500,10,0\n");
    const std::string near = write_survey(
        "near.csv", params + "# slot_north_m: 0\n# slot_east_m: 2\n# hole_diameter: 8.5in\n",
        "0,0,0\n500,10,0\n1000,20,0\n");
    auto run = [&](const std::string &off) {
        return run_cli({"clearance", "--reference", ref, "--offset", off, "--model", model});
    };
    auto r = run(same);
    EXPECT_EQ(r.exit_code, 2);
    EXPECT_NE(r.err.find("same.csv"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("identical"), std::string::npos) << r.err;
    r = run(deep);
    EXPECT_EQ(r.exit_code, 2);
    EXPECT_NE(r.err.find("deep.csv"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("no common depth"), std::string::npos) << r.err;
    r = run(noslot);
    EXPECT_EQ(r.exit_code, 2);
    EXPECT_NE(r.err.find("noslot.csv"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("slot_north_m"), std::string::npos) << r.err;
    r = run(nohole);
    EXPECT_EQ(r.exit_code, 2);
    EXPECT_NE(r.err.find("nohole.csv"), std::string::npos) << r.err;
    r = run(ref);
    EXPECT_EQ(r.exit_code, 2);
    EXPECT_NE(r.err.find("reference survey itself"), std::string::npos) << r.err;
    // 2 m apart: SF < 1 -> exit 1, rows say stop, nothing non-finite.
    r = run(near);
    EXPECT_EQ(r.exit_code, 1) << r.err;
    EXPECT_NE(r.out.find(",stop"), std::string::npos);
    EXPECT_EQ(r.out.find("nan"), std::string::npos);
    EXPECT_EQ(r.out.find("inf"), std::string::npos);
    // A policy file without 'stop' is rejected with its name.
    const std::string pol = eou::test::scratch_dir() + "policy.txt";
    eou::test::write_file(pol, "caution: 2\n");
    r = run_cli(
        {"clearance", "--reference", ref, "--offset", near, "--model", model, "--policy", pol});
    EXPECT_EQ(r.exit_code, 2);
    EXPECT_NE(r.err.find("policy.txt"), std::string::npos) << r.err;
    eou::test::write_file(pol, "stop: 0.5\nwarn: x\n");
    r = run_cli(
        {"clearance", "--reference", ref, "--offset", near, "--model", model, "--policy", pol});
    EXPECT_EQ(r.exit_code, 2);
    EXPECT_NE(r.err.find("policy.txt:2:"), std::string::npos) << r.err;
}

} // namespace
