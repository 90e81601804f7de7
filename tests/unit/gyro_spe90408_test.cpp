// SPE 90408 Example Models (Appendix D) against the paper's reference covariances (Appendix E),
// and the formula-term carry the example models need (docs/error-model.md §4.6,
// docs/gyro-model.md §9). The data, its provenance and the paper's acceptance criterion are in
// tests/data/gyro/spe90408/README.md:
//  - cases.csv: which eou model file runs on which survey, in which output unit (Table E2 is
//    in ft and ft², the others in m and m²), and the last MD to run (Model #2 stops before 90°);
//  - appendix_e_reference.csv: [NN, NE, NV, EE, EV, VV] per table, model and checkpoint MD;
//  - expected_fail.csv: cells that do not close, with the reason. A listed cell must still
//    fail, so the list cannot outlive the defect it records.
// Tolerance (the paper's): within ±1 % of the reference value, or ±2 units where |value| < 200.
#include "eou/error.hpp"
#include "eou/io/ipm_yaml.hpp"
#include "eou/propagate.hpp"
#include "eou/units.hpp"

#include "test_util.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <iterator>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <tuple>

namespace {

const std::string kDir = "tests/data/gyro/spe90408/";
const char* const kElements[6] = {"nn", "ne", "nv", "ee", "ev", "vv"};

// The acceptance criterion of SPE 90408 Appendix E.
bool within_paper_tolerance(double got, double ref) {
    if (std::fabs(ref) < 200.0) return std::fabs(got - ref) <= 2.0;
    return std::fabs(got - ref) <= 0.01 * std::fabs(ref);
}

struct Case {
    std::string well, model, model_file, survey, unit, max_md;
};

// The survey text, without the stations beyond max_md (empty: all). Example Model #2's z gyro is
// undefined at 90° (the paper gives no values past it), and eou refuses to run it there.
std::string survey_text(const Case& c) {
    const std::string text = eou::test::read_file(eou::test::source_path(c.survey));
    if (c.max_md.empty()) return text;
    std::istringstream in(text);
    std::string line, out;
    bool header = false;
    while (std::getline(in, line)) {
        if (line.empty() || line[0] == '#' || !header) {
            header = header || (!line.empty() && line[0] != '#');
            out += line + "\n";
            continue;
        }
        if (std::stod(line.substr(0, line.find(','))) <= std::stod(c.max_md)) out += line + "\n";
    }
    return out;
}

std::vector<Case> cases() {
    const auto t = eou::test::read_csv(eou::test::source_path(kDir + "cases.csv"));
    std::vector<Case> out;
    for (const auto& r : t.rows)
        out.push_back({r[t.column("well")], r[t.column("model")], r[t.column("model_file")],
                       r[t.column("survey")], r[t.column("unit")], r[t.column("max_md")]});
    return out;
}

// (well, model, md, element) -> reason
using CellKey = std::tuple<std::string, std::string, std::string, std::string>;
std::map<CellKey, std::string> expected_fail() {
    const auto t = eou::test::read_csv(eou::test::source_path(kDir + "expected_fail.csv"));
    std::map<CellKey, std::string> out;
    for (const auto& r : t.rows)
        out[{r[t.column("well")], r[t.column("model")], r[t.column("md")],
             r[t.column("element")]}] = r[t.column("reason")];
    return out;
}

TEST(Spe90408Tolerance, IsThePapersCriterion) {
    EXPECT_TRUE(within_paper_tolerance(21.0, 19.0));
    EXPECT_FALSE(within_paper_tolerance(21.01, 19.0));
    EXPECT_TRUE(within_paper_tolerance(-1.9, 0.0));
    EXPECT_TRUE(within_paper_tolerance(1010.0, 1000.0));
    EXPECT_FALSE(within_paper_tolerance(1010.5, 1000.0));
    EXPECT_TRUE(within_paper_tolerance(-35632.1, -35992.0)); // -1.0 %
    EXPECT_FALSE(within_paper_tolerance(-35631.0, -35992.0));
    EXPECT_FALSE(within_paper_tolerance(197.9, 200.0)); // 200 is "not < 200": 1 % = 2.0
}

// Every model/well pair in cases.csv against every checkpoint of its Appendix E table.
TEST(Spe90408AppendixE, ExampleModelsMatchTheReferenceCovariances) {
    const auto ref = eou::test::read_csv(eou::test::source_path(kDir + "appendix_e_reference.csv"));
    const auto xfail = expected_fail();
    std::set<CellKey> xfail_seen;
    const auto all = cases();
    ASSERT_FALSE(all.empty());
    int checked = 0;
    for (const Case& c : all) {
        std::vector<const std::vector<std::string>*> rows;
        for (const auto& r : ref.rows)
            if (r[ref.column("well")] == c.well && r[ref.column("model")] == c.model) {
                ASSERT_EQ(r[ref.column("unit")], c.unit) << "well " << c.well;
                rows.push_back(&r);
            }
        ASSERT_FALSE(rows.empty()) << "no reference rows for well " << c.well << " model " << c.model;
        const auto res = eou::test::run_cli({"run", "-m", eou::test::source_path(kDir + c.model_file),
                                             "-s", "-", "--columns", "md,cov", "--precision", "12",
                                             "--output-unit", c.unit},
                                            survey_text(c));
        ASSERT_EQ(res.exit_code, 0) << res.err;
        // Parse the table: md,cov_nn,cov_ee,cov_vv,cov_ne,cov_nv,cov_ev.
        std::map<double, std::map<std::string, double>> got;
        std::istringstream in(res.out);
        std::string line;
        std::vector<std::string> header;
        while (std::getline(in, line)) {
            if (line.empty() || line[0] == '#') continue;
            std::vector<std::string> f;
            std::stringstream ls(line);
            std::string cell;
            while (std::getline(ls, cell, ',')) f.push_back(cell);
            if (header.empty()) {
                header = f;
                continue;
            }
            for (std::size_t i = 1; i < f.size() && i < header.size(); ++i)
                got[std::stod(f[0])][header[i].substr(4)] = std::stod(f[i]);
        }
        for (const auto* r : rows) {
            // Table E2's checkpoints are station MDs in whole feet (7102 for the station at
            // 7102.16 ft, 9398 for 9398.5 ft): the nearest station, within one depth unit.
            const std::string md = (*r)[ref.column("md")];
            auto it = got.lower_bound(std::stod(md));
            if (it == got.end() || (it != got.begin() && std::fabs(std::prev(it)->first - std::stod(md)) <
                                                             std::fabs(it->first - std::stod(md))))
                it = std::prev(it);
            ASSERT_LE(std::fabs(it->first - std::stod(md)), 1.0)
                << "no station within 1 " << c.unit << " of checkpoint MD " << md;
            for (const char* e : kElements) {
                const double want = std::stod((*r)[ref.column(e)]);
                const double have = it->second.at(e);
                const bool ok = within_paper_tolerance(have, want);
                const CellKey key{c.well, c.model, md, e};
                const auto xf = xfail.find(key);
                std::ostringstream what;
                what << "SPE 90408 Table " << (*r)[ref.column("table")] << " model #" << c.model
                     << " MD " << md << " " << c.unit << " " << e << ": eou " << have
                     << ", paper " << want;
                if (xf != xfail.end()) {
                    xfail_seen.insert(key);
                    EXPECT_FALSE(ok) << what.str() << " now closes; remove it from expected_fail.csv ("
                                     << xf->second << ")";
                } else {
                    EXPECT_TRUE(ok) << what.str() << " (tolerance ±1 % or ±2 units below 200)";
                }
                ++checked;
            }
        }
    }
    for (const auto& [key, reason] : xfail)
        EXPECT_TRUE(xfail_seen.count(key)) << "expected_fail.csv names a cell no case checks: "
                                           << std::get<0>(key) << "/" << std::get<1>(key) << "/"
                                           << std::get<2>(key) << "/" << std::get<3>(key);
    EXPECT_GT(checked, 0);
}

// A formula term with a carry keeps the value of its formula at the initialisation point, exactly
// as the built-in weighting does (docs/error-model.md §4.6). Before, the carry of a formula term
// was accepted and ignored: the term was cut at its active range instead.
TEST(Spe90408FormulaCarry, FormulaTermCarriesLikeTheBuiltIn) {
    const std::string head = R"(ipm_format: 1
model: {id: T, short_name: T, framework: Other}
parameters:
  gyro: {configuration: xy, mode: hybrid, static_end_inc: {value: 17, unit: deg},
         init_inc: {value: 17, unit: deg}, running_speed: {value: 2160, unit: m/hr}}
terms:
)";
    const std::string b1 = "Sin(AzT) / (EarthRate * Cos(Latitude) * Cos(Inc))";
    const std::string rn = "NoiseReductionFactor * Sqrt(1 - Cos(AzT)^2 * Sin(Inc)^2) / "
                           "(EarthRate * Cos(Latitude) * Cos(Inc))";
    const std::string freeze = "active_inc: {max: {value: 17, unit: deg}}, carry: freeze_above_max";
    const std::string init = "active_inc: {min: {value: 17, unit: deg}}, carry: init_only";
    const auto builtin = eou::io::load_ipm_yaml_string(
        head + "  - {code: A, weighting: GXY-B1, magnitude: 0.1, unit: deg/hr, propagation: S, " +
            freeze + "}\n  - {code: B, weighting: GXY-RN, magnitude: 0.1, unit: deg/hr, "
                     "propagation: S, " + init + "}\n",
        "builtin");
    const auto formula = eou::io::load_ipm_yaml_string(
        head + "  - {code: A, formula: {azimuth: \"" + b1 +
            "\"}, magnitude: 0.1, unit: deg/hr, propagation: S, " + freeze +
            "}\n  - {code: B, formula: {azimuth: \"" + rn +
            "\"}, magnitude: 0.1, unit: deg/hr, propagation: S, " + init + "}\n",
        "formula");
    // Build to 40°, drop back to 5° and build again (two continuous sections), azimuth turning.
    eou::WellGeometry g;
    double tvd = 0;
    for (int k = 0; k <= 60; ++k) {
        const double deg = k < 20 ? 2.0 * k : (k < 38 ? 40.0 - 2.0 * (k - 20) : 4.0 + 2.0 * (k - 38));
        const double inc = deg * eou::units::kDeg;
        if (k > 0) tvd += 30.0 * 0.5 * (std::cos(inc) + std::cos(g.inc.back()));
        g.md.push_back(30.0 * k);
        g.inc.push_back(inc);
        g.azi.push_back((30.0 + 3.0 * k) * eou::units::kDeg);
        g.tvd.push_back(tvd);
    }
    eou::WellParameters p;
    p.latitude = 60 * eou::units::kDeg;
    p.gravity = 9.80665;
    eou::PropagationOptions opt;
    opt.block_size = 7; // the carry state crosses blocks
    const auto rb = eou::propagate(builtin, g, p, opt);
    const auto rf = eou::propagate(formula, g, p, opt);
    ASSERT_EQ(rb.total.nn.size(), rf.total.nn.size());
    bool nonzero_above = false;
    for (std::size_t k = 0; k < rb.total.nn.size(); ++k) {
        const double s = 1e-12 * (1.0 + std::fabs(rb.total.nn[k]) + std::fabs(rb.total.ee[k]));
        EXPECT_NEAR(rf.total.nn[k], rb.total.nn[k], s) << "station " << k;
        EXPECT_NEAR(rf.total.ee[k], rb.total.ee[k], s) << "station " << k;
        EXPECT_NEAR(rf.total.ne[k], rb.total.ne[k], s) << "station " << k;
        if (k > 25 && rb.total.ee[k] > 0) nonzero_above = true;
    }
    EXPECT_TRUE(nonzero_above);
}

// A carry on a term that has no pointwise weight (a continuous-gyro recurrence, XCL) was accepted
// and ignored; it is refused, naming the term.
TEST(Spe90408FormulaCarry, CarryOnARecurrenceIsRefused) {
    const auto m = eou::io::load_ipm_yaml_string(R"(ipm_format: 1
model: {id: T, short_name: T, framework: Other}
parameters:
  gyro: {configuration: xy, mode: hybrid, static_end_inc: {value: 17, unit: deg},
         init_inc: {value: 17, unit: deg}, running_speed: {value: 2160, unit: m/hr}}
terms:
  - {code: GD, recurrence: {type: drift, factor: xy}, magnitude: 0.5, unit: deg/hr,
     propagation: S, active_inc: {max: {value: 17, unit: deg}}, carry: freeze_above_max}
)",
                                                 "recurrence-carry");
    eou::WellGeometry g;
    for (int k = 0; k < 4; ++k) {
        g.md.push_back(30.0 * k);
        g.inc.push_back(10.0 * k * eou::units::kDeg);
        g.azi.push_back(0.5);
        g.tvd.push_back(29.0 * k);
    }
    eou::WellParameters p;
    p.latitude = 0.5;
    p.gravity = 9.80665;
    try {
        eou::propagate(m, g, p);
        FAIL() << "a carry on a recurrence term was accepted";
    } catch (const eou::ModelError& e) {
        EXPECT_NE(std::string(e.what()).find("term GD: carry is only possible"), std::string::npos)
            << e.what();
    }
}

} // namespace
