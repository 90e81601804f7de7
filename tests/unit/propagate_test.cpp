// Worked examples of docs/error-model.md §6.1 (thesis check), §6.2 (three-station W1) and §6.3 (vertical
// singular W2), through the YAML loader and the streaming propagator.
#include "eou/io/ipm_yaml.hpp"
#include "eou/propagate.hpp"
#include "eou/units.hpp"
#include "eou/well.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

using namespace eou;

namespace {

constexpr double kDeg = units::kDeg;

ToolModel model_from(const std::string& framework, bool full_first, const std::string& terms) {
    const std::string text = "ipm_format: 1\nmodel: {id: T, short_name: T, framework: " + framework +
                             "}\nparameters:\n  first_station_full_interval: " +
                             (full_first ? "true" : "false") + "\nterms:\n" + terms;
    return io::load_ipm_yaml_string(text, "inline.yaml");
}

Survey survey_of(std::initializer_list<std::array<double, 3>> rows) {
    Survey s;
    s.source = "inline.csv";
    for (const auto& r : rows) {
        s.md.push_back(r[0]);
        s.inc.push_back(r[1] * kDeg);
        s.azi.push_back(r[2] * kDeg);
        s.line.push_back(0);
    }
    return s;
}

PropagationResult run(const ToolModel& m, const Survey& s, WellParameters p = {}) {
    PreparedWell w = prepare_well(m, s, p, PositionMethod::MinimumCurvature);
    PropagationOptions o;
    o.per_term = true;
    return propagate(m, w.geometry, w.params, o);
}

// Compares a value printed with n significant digits: half a unit of the last digit.
void expect_printed(double actual, double printed, int digits, const std::string& what) {
    const double tol = 0.5 * std::pow(10.0, std::floor(std::log10(std::fabs(printed))) - (digits - 1));
    EXPECT_NEAR(actual, printed, tol * 1.0000001) << what;
}

// §6.1: one interval 0 -> 3 m, I 0 -> 5 deg, A 0 -> 30 deg; an error at station 1 only.
// The single error vector e*_1 = sigma P_1 w gives C = e e^T: |dN| = sqrt(NN), and the signs
// of dN, dE, dV follow from the off-diagonal terms.
void check_vector(const Cov6& c, double dn, double de, double dv, const std::string& what) {
    expect_printed(std::sqrt(c.nn), std::fabs(dn), 6, what + " |dN|");
    expect_printed(std::sqrt(c.ee), std::fabs(de), 6, what + " |dE|");
    if (dv != 0) {
        expect_printed(std::sqrt(c.vv), std::fabs(dv), 5, what + " |dV|");
    } else {
        EXPECT_EQ(c.vv, 0.0) << what;
    }
    EXPECT_GT(c.ne * dn * de, 0) << what << ": sign of dN*dE";
    if (dv != 0) {
        EXPECT_GT(c.nv * dn * dv, 0) << what << ": sign of dN*dV";
    }
}

TEST(WorkedExample61, InclinationAndAzimuthErrorRev4AndRev5) {
    const Survey s = survey_of({{{0, 0, 0}}, {{3, 5, 30}}});
    const std::string terms = "  - {code: DI, formula: {inclination: \"1\"}, magnitude: 0.01, unit: deg, propagation: R}\n"
                              "  - {code: DA, formula: {azimuth: \"1\"}, magnitude: 1, unit: deg, propagation: R}\n";
    const auto r4 = run(model_from("ISCWSA Rev4", false, terms), s);
    check_vector(r4.per_term[0].at(1), 2.25862e-4, 1.30402e-4, -2.28173e-5, "Rev4 dI");
    check_vector(r4.per_term[1].at(1), -1.14087e-3, 1.97604e-3, 0, "Rev4 dA");
    const auto r5 = run(model_from("ISCWSA Rev5", true, terms), s);
    check_vector(r5.per_term[0].at(1), 4.51724e-4, 2.60803e-4, -4.56346e-5, "Rev5 dI");
    check_vector(r5.per_term[1].at(1), -2.28173e-3, 3.95208e-3, 0, "Rev5 dA");
}

// §6.2: (0,0,0), (100,10,45), (200,20,45); DRFR R, DSFS S, XYM1 S. Values printed with 11
// significant digits.
struct Expected62 {
    const char* term;
    bool rev5;
    int k;
    double v[6];
};

const Expected62 kTable62[] = {
    {"DRFR", false, 1, {4.6172837211e-4, 4.6172837211e-4, 1.2064601813e-1, 4.6172837211e-4, 7.4636244246e-3, 7.4636244246e-3}},
    {"DRFR", false, 2, {5.8630275594e-3, 5.8630275594e-3, 1.1353724673e-1, 5.8630275594e-3, 2.1043983663e-2, 2.1043983663e-2}},
    {"DRFR", true, 1, {4.6172837211e-4, 4.6172837211e-4, 1.2064601813e-1, 4.6172837211e-4, 7.4636244246e-3, 7.4636244246e-3}},
    {"DRFR", true, 2, {5.8630275594e-3, 5.8630275594e-3, 1.1353724673e-1, 5.8630275594e-3, 2.1043983663e-2, 2.1043983663e-2}},
    {"DSFS", false, 1, {1.1820246326e-5, 1.1820246326e-5, 3.0885380641e-3, 1.1820246326e-5, 1.9106878527e-4, 1.9106878527e-4}},
    {"DSFS", false, 2, {1.8626163625e-4, 1.8626163625e-4, 1.1981628984e-2, 1.8626163625e-4, 1.4938935101e-3, 1.4938935101e-3}},
    {"DSFS", true, 2, {1.8626163625e-4, 1.8626163625e-4, 1.1981628984e-2, 1.8626163625e-4, 1.4938935101e-3, 1.4938935101e-3}},
    {"XYM1", false, 1, {1.1135459075e-4, 1.1135459075e-4, 6.9242966229e-6, 1.1135459075e-4, -2.7767827007e-5, -2.7767827007e-5}},
    {"XYM1", false, 2, {1.6758453732e-3, 1.6758453732e-3, 2.3935334416e-4, 1.6758453732e-3, -6.3333971483e-4, -6.3333971483e-4}},
    {"XYM1", true, 1, {4.4541836301e-4, 4.4541836301e-4, 2.7697186492e-5, 4.4541836301e-4, -1.1107130803e-4, -1.1107130803e-4}},
    {"XYM1", true, 2, {2.6511746759e-3, 2.6511746759e-3, 3.2769885553e-4, 2.6511746759e-3, -9.3208739241e-4, -9.3208739241e-4}},
};

TEST(WorkedExample62, ThreeStationCovariances) {
    const Survey s = survey_of({{{0, 0, 0}}, {{100, 10, 45}}, {{200, 20, 45}}});
    const std::string terms = "  - {code: DRFR, weighting: DREF, magnitude: 0.35, unit: m, propagation: R}\n"
                              "  - {code: DSFS, weighting: DSF, magnitude: 5.6e-4, unit: \"-\", propagation: S}\n"
                              "  - {code: XYM1, weighting: XYM1, magnitude: 0.1, unit: deg, propagation: S}\n";
    const auto r4 = run(model_from("ISCWSA Rev4", false, terms), s);
    const auto r5 = run(model_from("ISCWSA Rev5", true, terms), s);
    const char* names[6] = {"NN", "EE", "VV", "NE", "NV", "EV"};
    for (const auto& e : kTable62) {
        const auto& r = e.rev5 ? r5 : r4;
        std::size_t t = 0;
        while (r.term_codes[t] != e.term) ++t;
        const Cov6 c = r.per_term[t].at(static_cast<std::size_t>(e.k));
        const double got[6] = {c.nn, c.ee, c.vv, c.ne, c.nv, c.ev};
        for (int i = 0; i < 6; ++i)
            expect_printed(got[i], e.v[i], 11, std::string("docs/error-model.md §6.2 ") + e.term + (e.rev5 ? " Rev5" : " Rev4") +
                                                   " K=" + std::to_string(e.k) + " " + names[i]);
    }
}

// §6.3: vertical stations (0,0,0), (30,0,0), (60,0,0), (90,3,45); singular vectors.
TEST(WorkedExample63, VerticalSingularTerms) {
    const Survey s = survey_of({{{0, 0, 0}}, {{30, 0, 0}}, {{60, 0, 0}}, {{90, 3, 45}}});
    WellParameters p;
    p.declination = -4 * kDeg;
    p.dip = 72 * kDeg;
    p.gravity = 9.80665;
    p.btotal = 50000;
    const std::string rev4_terms = "  - {code: ABXY-TI2S, weighting: ABXY-TI2, magnitude: 0.004, unit: m/s2, propagation: S}\n"
                                   "  - {code: XYM3, weighting: XYM3, magnitude: 0.1, unit: deg, propagation: S}\n";
    const std::string rev5_terms = "  - {code: ABXY-TI2S, weighting: ABXY-TI2, magnitude: 0.004, unit: m/s2, propagation: S}\n"
                                   "  - {code: XYM3E, weighting: XYM3E, magnitude: 0.3, unit: deg, propagation: R}\n";
    const auto r4 = run(model_from("ISCWSA Rev4", false, rev4_terms), s, p);
    const auto r5 = run(model_from("ISCWSA Rev5", true, rev5_terms), s, p);
    struct Row { const PropagationResult* r; int term, k; double nn, ee, ne; };
    const Row rows[] = {
        {&r4, 0, 1, 0, 3.7433561580e-5, 0},
        {&r4, 0, 2, 0, 3.3690205422e-4, 0},
        {&r4, 0, 3, 1.4924200755e-5, 8.0295011547e-4, -1.0946866547e-4},
        {&r5, 0, 1, 0, 1.4973424632e-4, 0},
        {&r5, 0, 2, 0, 5.9893698529e-4, 0},
        {&r5, 0, 3, 1.4924200755e-5, 1.1871244021e-3, -1.3310478165e-4},
        {&r4, 1, 1, 6.8538919452e-4, 0, 0},
        {&r4, 1, 2, 6.1685027507e-3, 0, 0},
        {&r5, 1, 1, 2.4674011003e-2, 0, 0},
        {&r5, 1, 2, 6.1685027507e-2, 0, 0},
    };
    for (const auto& row : rows) {
        const Cov6 c = row.r->per_term[static_cast<std::size_t>(row.term)].at(static_cast<std::size_t>(row.k));
        const std::string what = "docs/error-model.md §6.3 " + row.r->term_codes[static_cast<std::size_t>(row.term)] +
                                 " K=" + std::to_string(row.k);
        const double floor = 1e-18; // "0" in the table: exact zero up to round-off
        if (row.nn == 0) EXPECT_NEAR(c.nn, 0, floor) << what; else expect_printed(c.nn, row.nn, 11, what + " NN");
        if (row.ee == 0) EXPECT_NEAR(c.ee, 0, floor) << what; else expect_printed(c.ee, row.ee, 11, what + " EE");
        if (row.ne == 0) EXPECT_NEAR(c.ne, 0, floor) << what; else expect_printed(c.ne, row.ne, 11, what + " NE");
        if (row.k <= 2) {
            EXPECT_NEAR(c.vv, 0, floor) << what;
            EXPECT_NEAR(c.nv, 0, floor) << what;
            EXPECT_NEAR(c.ev, 0, floor) << what;
        }
    }
    // Hand check of §6.3: Rev 5 ABXY-TI2S, K = 1: EE = (0.004 * 30 / 9.80665)^2.
    EXPECT_NEAR(r5.per_term[0].at(1).ee, std::pow(0.004 * 30 / 9.80665, 2), 1e-18);
}

// A formula with a 1/sin(Inc) azimuth weight and a singular block reproduces the built-in
// XYM3E at vertical and non-vertical stations (docs/ipm-yaml.md §7 example).
TEST(Formula, Xym3eAsFormulaEqualsBuiltin) {
    const Survey s = survey_of({{{0, 0, 0}}, {{5, 0, 0}}, {{30, 0, 0}}, {{60, 3, 45}}, {{64, 7, 80}}, {{100, 12, 100}}});
    const std::string terms =
        "  - {code: B, weighting: XYM3E, magnitude: 0.3, unit: deg, propagation: R}\n"
        "  - code: F\n"
        "    formula:\n"
        "      depth: \"0\"\n"
        "      inclination: \"Max(1, Sqrt(10/(MD-MDPrev))) * Abs(Cos(Inc)) * Cos(AzT)\"\n"
        "      azimuth: \"-Max(1, Sqrt(10/(MD-MDPrev))) * Abs(Cos(Inc)) * Sin(AzT) / Sin(Inc)\"\n"
        "    singular: {north: \"Max(1, Sqrt(10/(MD-MDPrev)))\", east: \"0\", vertical: \"0\"}\n"
        "    magnitude: 0.3\n    unit: deg\n    propagation: R\n";
    const auto r = run(model_from("ISCWSA Rev5", true, terms), s);
    for (std::size_t k = 0; k < s.size(); ++k) {
        const Cov6 a = r.per_term[0].at(k), b = r.per_term[1].at(k);
        const double scale = std::max({a.nn, a.ee, a.vv, 1e-30});
        EXPECT_NEAR(a.nn, b.nn, 1e-12 * scale) << k;
        EXPECT_NEAR(a.ee, b.ee, 1e-12 * scale) << k;
        EXPECT_NEAR(a.vv, b.vv, 1e-12 * scale) << k;
        EXPECT_NEAR(a.ne, b.ne, 1e-12 * scale) << k;
    }
    EXPECT_TRUE(r.warnings.empty());
}

// Block size must not change any result (the streaming seams).
TEST(Propagator, BlockSizeInvariance) {
    const Survey s = survey_of({{{0, 0, 0}}, {{30, 1, 10}}, {{60, 4, 20}}, {{90, 8, 30}}, {{120, 12, 35}}, {{150, 15, 40}}, {{180, 15, 40}}});
    const std::string terms = "  - {code: DRFR, weighting: DREF, magnitude: 0.35, unit: m, propagation: R}\n"
                              "  - {code: XYM1, weighting: XYM1, magnitude: 0.1, unit: deg, propagation: S}\n"
                              "  - {code: XCLA, weighting: XCLA, magnitude: 0.167, unit: \"-\", propagation: R}\n";
    const ToolModel m = model_from("ISCWSA Rev5", true, terms);
    PreparedWell w = prepare_well(m, s, {}, PositionMethod::MinimumCurvature);
    PropagationOptions a, b;
    a.block_size = 1;
    b.block_size = 1000;
    const auto ra = propagate(m, w.geometry, w.params, a), rb = propagate(m, w.geometry, w.params, b);
    for (std::size_t k = 0; k < s.size(); ++k) {
        EXPECT_EQ(ra.total.nn[k], rb.total.nn[k]);
        EXPECT_EQ(ra.total.ev[k], rb.total.ev[k]);
    }
}

TEST(Propagator, MissingWellParameterIsAnError) {
    const Survey s = survey_of({{{0, 0, 0}}, {{30, 1, 10}}});
    const ToolModel m = model_from("ISCWSA Rev5", true,
                                   "  - {code: MBZ, weighting: MBZ, magnitude: 70, unit: nT, propagation: S}\n");
    PreparedWell w = prepare_well(m, s, {}, PositionMethod::MinimumCurvature);
    try {
        propagate(m, w.geometry, w.params);
        FAIL() << "expected ModelError";
    } catch (const ModelError& e) {
        EXPECT_NE(std::string(e.what()).find("--btotal"), std::string::npos) << e.what();
    }
}

} // namespace
