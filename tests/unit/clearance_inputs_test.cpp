// The clearance inputs read from survey metadata and policy files (src/eou/io/clearance_inputs.hpp,
// docs/clearance.md §1 and §5): hole diameters with units, the slot, the policy thresholds.
// Reference values: the unit definitions (1 in = 0.0254 m exactly) and the rules of
// docs/clearance.md.
#include "eou/io/clearance_inputs.hpp"

#include "eou/error.hpp"
#include "eou/io/survey_csv.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <sstream>
#include <string>

using namespace eou;

namespace {

Survey survey_with(const std::string &metadata) {
    std::istringstream in(metadata + "md,inc,azi\n0,0,0\n100,10,20\n");
    return io::read_survey_csv(in, "well.csv").survey;
}

} // namespace

TEST(ClearanceInputs, HoleDiametersNeedAUnit) {
    EXPECT_DOUBLE_EQ(*io::parse_hole_diameter("8.5in"), 8.5 * 0.0254);
    EXPECT_DOUBLE_EQ(*io::parse_hole_diameter("8.5\""), 8.5 * 0.0254);
    EXPECT_DOUBLE_EQ(*io::parse_hole_diameter(" 216 mm"), 0.216);
    EXPECT_DOUBLE_EQ(*io::parse_hole_diameter("0.2159m"), 0.2159);
    EXPECT_FALSE(io::parse_hole_diameter("8.5"));   // no unit
    EXPECT_FALSE(io::parse_hole_diameter("8.5ft")); // not a hole unit
    EXPECT_FALSE(io::parse_hole_diameter("-1in"));
    EXPECT_FALSE(io::parse_hole_diameter("nanin"));
}

TEST(ClearanceInputs, DiameterGivenOverridesMetadataAndIsRangeChecked) {
    const Survey s =
        survey_with("# slot_north_m: 5\n# slot_east_m: -3\n# hole_diameter: 12.25in\n");
    const io::HoleDiameter meta = io::hole_diameter(s, "well.csv", "", "--offset-diameter");
    EXPECT_DOUBLE_EQ(meta.metres, 12.25 * 0.0254);
    EXPECT_EQ(meta.source, "metadata");
    const io::HoleDiameter given = io::hole_diameter(s, "well.csv", "311mm", "--offset-diameter");
    EXPECT_DOUBLE_EQ(given.metres, 0.311);
    EXPECT_EQ(given.source, "--offset-diameter");
    try {
        io::hole_diameter(s, "well.csv", "11m", "--offset-diameter");
        FAIL() << "11 m accepted";
    } catch (const InputError &e) {
        EXPECT_EQ(e.where().file, "--offset-diameter");
        EXPECT_NE(std::string(e.what()).find("outside the accepted range [0, 10] m"),
                  std::string::npos)
            << e.what();
    }
    const Survey none = survey_with("# slot_north_m: 0\n# slot_east_m: 0\n");
    EXPECT_THROW(io::hole_diameter(none, "well.csv", "", "--offset-diameter"), InputError);
    const Vec3 slot = io::survey_slot(s);
    EXPECT_EQ(slot[0], 5.0);
    EXPECT_EQ(slot[1], -3.0);
    EXPECT_EQ(slot[2], 0.0);
    try {
        io::survey_slot(survey_with("# slot_north_m: 1\n"));
        FAIL() << "a slot without east accepted";
    } catch (const InputError &e) {
        EXPECT_EQ(e.where().field, "slot_east_m");
    }
}

TEST(ClearanceInputs, PolicyThresholdsSortedAndNeedStop) {
    const auto def = io::read_clearance_policy("");
    ASSERT_EQ(def.size(), 2u);
    EXPECT_EQ(io::clearance_stop(def), 1.0);
    EXPECT_EQ(io::clearance_status(0.99, def), "stop");
    EXPECT_EQ(io::clearance_status(1.0, def), "caution"); // status when SF < threshold
    EXPECT_EQ(io::clearance_status(1.5, def), "ok");
    const auto p = io::clearance_policy({{"review", 2.0}, {"stop", 1.2}, {"alert", 1.6}}, "p");
    ASSERT_EQ(p.size(), 3u);
    EXPECT_EQ(p[0].name, "stop");
    EXPECT_EQ(p[2].name, "review");
    EXPECT_EQ(io::clearance_status(1.7, p), "review");
    EXPECT_THROW(io::clearance_policy({{"caution", 1.5}}, "p"), InputError);
    EXPECT_THROW(io::clearance_policy({{"stop", 1.0}, {"stop", 2.0}}, "p"), InputError);
    EXPECT_THROW(io::clearance_policy({{"stop", std::nan("")}}, "p"), InputError);
}
