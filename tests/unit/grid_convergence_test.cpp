// Grid convergence by PROJ (grid_convergence.hpp) against the transverse Mercator series of
// Snyder, "Map Projections -- A Working Manual", USGS Professional Paper 1395 (1987), §8:
// γ = Δλ sinφ [1 + (Δλ² cos²φ / 3)(1 + 3η² + 2η⁴) + (Δλ⁴ cos⁴φ / 15)(2 − tan²φ)],
// η² = e'² cos²φ (WGS 84 e'² = 0.00673949674228), Δλ the longitude from the central meridian.
// The truncated terms are below 1e-9 rad within a UTM zone (|Δλ| <= 3°).
#include "test_util.hpp"

#include "eou/error.hpp"
#include "eou/grid_convergence.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace {

constexpr double kDeg = 3.14159265358979323846 / 180.0;

double series(double lat, double dlon) {
    const double ep2 = 0.00673949674228, c = std::cos(lat), t = std::tan(lat), n2 = ep2 * c * c;
    const double l2 = dlon * dlon * c * c;
    return dlon * std::sin(lat) *
           (1 + l2 / 3 * (1 + 3 * n2 + 2 * n2 * n2) + l2 * l2 / 15 * (2 - t * t));
}

TEST(GridConvergence, UtmMatchesTheTransverseMercatorSeries) {
    // Zone 31 (central meridian 3° E), north and south; zone 10 N.
    struct Case {
        const char* crs;
        double lat, lon, cm;
    };
    for (const Case& k : {Case{"31N", 60, 2.8, 3}, Case{"31N", 60, 5.9, 3}, Case{"31N", 10, 0.2, 3},
                          Case{"EPSG:32631", 45, 4.5, 3}, Case{"31S", -30, 1.0, 3},
                          Case{"UTM10N", 48, -124.5, -123}}) {
        const double g = eou::grid_convergence(k.crs, k.lat * kDeg, k.lon * kDeg);
        EXPECT_NEAR(g, series(k.lat * kDeg, (k.lon - k.cm) * kDeg), 2e-9)
            << k.crs << " at " << k.lat << ", " << k.lon;
    }
    // East of the central meridian in the north, grid north is east of true north (γ > 0).
    EXPECT_GT(eou::grid_convergence("31N", 60 * kDeg, 4 * kDeg), 0.0);
    EXPECT_LT(eou::grid_convergence("31N", 60 * kDeg, 2 * kDeg), 0.0);
}

TEST(GridConvergence, UtmZoneShorthands) {
    EXPECT_EQ(eou::crs_code("31N"), "EPSG:32631");
    EXPECT_EQ(eou::crs_code("utm 31s"), "EPSG:32731");
    EXPECT_EQ(eou::crs_code("UTM1N"), "EPSG:32601");
    EXPECT_EQ(eou::crs_code("61N"), "61N");
    EXPECT_EQ(eou::crs_code("EPSG:27700"), "EPSG:27700");
}

TEST(GridConvergence, UnknownOrGeographicCrsIsAnInputError) {
    EXPECT_THROW(eou::grid_convergence("EPSG:999999", 0.5, 0.1), eou::InputError);
    EXPECT_THROW(eou::grid_convergence("EPSG:4326", 0.5, 0.1), eou::InputError); // not projected
    EXPECT_THROW(eou::grid_convergence("no such thing", 0.5, 0.1), eou::InputError);
}

// A grid survey with --crs: the header says where the convergence came from, and the rows equal
// a run given that convergence explicitly.
TEST(GridConvergence, RunUsesItAndSaysSo) {
    const std::string survey = "# latitude_deg: 60\n# longitude_deg: 2.8\n# btotal_nT: 50000\n"
                               "# dip_deg: 72\n# declination_deg: -4\nmd,inc,azi_grid\n0,0,0\n"
                               "300,10,45\n600,20,50\n";
    const auto a = eou::test::run_cli({"run", "-m", "models/iscwsa-mwd-rev5.yaml", "-s", "-",
                                       "--crs", "31N"}, survey);
    ASSERT_EQ(a.exit_code, 0) << a.err;
    EXPECT_NE(a.out.find("# grid convergence: -0.1732052575 deg from PROJ, EPSG:32631 at latitude "
                         "60 deg, longitude 2.8 deg"),
              std::string::npos)
        << a.out;
    const double g = eou::grid_convergence("31N", 60 * kDeg, 2.8 * kDeg) / kDeg;
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.17g", g);
    const auto b = eou::test::run_cli({"run", "-m", "models/iscwsa-mwd-rev5.yaml", "-s", "-",
                                       "--convergence", buf}, survey);
    ASSERT_EQ(b.exit_code, 0) << b.err;
    auto rows = [](const std::string& out) { return out.substr(out.find("\nmd,")); };
    EXPECT_EQ(rows(a.out), rows(b.out));
    const auto c = eou::test::run_cli({"run", "-m", "models/iscwsa-mwd-rev5.yaml", "-s", "-",
                                       "--crs", "31N", "--longitude", "2.8"},
                                      "# btotal_nT: 50000\n# dip_deg: 72\n# declination_deg: -4\n"
                                      "md,inc,azi_grid\n0,0,0\n300,10,45\n");
    EXPECT_EQ(c.exit_code, 2);
    EXPECT_NE(c.err.find("but the latitude is not"), std::string::npos) << c.err;
}

} // namespace
