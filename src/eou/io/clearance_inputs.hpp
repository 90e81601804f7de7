// What a clearance run takes from each well's survey and from its policy file
// (docs/clearance.md, docs/cli.md "eou clearance"): the slot (wellhead in the common site
// frame: metadata slot_north_m, slot_east_m, optional slot_tvd_m, m), the hole diameter
// (a length with unit: 8.5in, 216mm, 0.2159m; given, else metadata hole_diameter; 0 to 10 m),
// the thresholds that name a row's status, and the checks of an offset against the reference.
// One implementation for `eou clearance` (src/cli/cmd_clearance.cpp) and the Python module's
// eou.clearance (python/eou_module.cpp).
#pragma once

#include "eou/clearance.hpp"
#include "eou/model.hpp"
#include "eou/propagate.hpp"
#include "eou/survey.hpp"

#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace eou::io {

// "8.5in", "8.5\"", "216mm", "0.2159m" -> m; spaces ignored. A bare number has no unit: nullopt.
std::optional<double> parse_hole_diameter(const std::string &text);

// The value of metadata line `key`, or nullptr.
const std::string *survey_metadata(const Survey &s, const std::string &key);

// slot_north_m, slot_east_m (required) and slot_tvd_m (0 when absent): InputError naming the
// survey and the key otherwise.
Vec3 survey_slot(const Survey &s);

struct HoleDiameter {
    double metres = 0;
    std::string source; // `option` when given, else "metadata"
};
// `given` (non-empty) is parsed, errors located at `option`; otherwise the survey's
// hole_diameter metadata, errors located at `path`. Range [0, 10] m.
HoleDiameter hole_diameter(const Survey &s, const std::string &path, const std::string &given,
                           const std::string &option);

// A survey as a well of a clearance run: prepared with `model` (minimum curvature; `cli` the
// well parameters that override the survey's), slot and hole diameter as above.
struct ClearanceWellInput {
    std::unique_ptr<ClearanceWell> well;
    std::vector<std::string> warnings;
    std::string diameter_source;
};
ClearanceWellInput clearance_well(const Survey &s, const std::string &name, const ToolModel &model,
                                  const WellParameters &cli, const TimeBase &time,
                                  const std::string &diameter, const std::string &diameter_option);

// InputError (located at the offset) when the offset is a copy of the reference (same stations
// and slot: every D would be 0) or has no MD in common with it.
void check_offset(const ClearanceWell &ref, const std::string &ref_name, const ClearanceWell &off,
                  const std::string &off_name);

// Work bound of ClearanceOptions::step: at most 1e7 reference points (InputError at `option`).
void check_reference_step(const ClearanceWell &ref, double step, const std::string &option);

// Status thresholds: a row's status is the name of the lowest threshold its SF is below, "ok"
// above all; "stop" is required (exit 1 of the CLI below it).
struct ClearanceThreshold {
    std::string name;
    double below = 0;
};
// Sorted by threshold; InputError at `where` when a name repeats, is empty, a value is not
// finite, or there is no "stop".
std::vector<ClearanceThreshold> clearance_policy(std::vector<ClearanceThreshold> thresholds,
                                                 const std::string &where);
// A file of "name: value" lines ('#' comments); empty path: stop 1.0, caution 1.5.
std::vector<ClearanceThreshold> read_clearance_policy(const std::string &path);
std::string clearance_status(double sf, const std::vector<ClearanceThreshold> &policy);
double clearance_stop(const std::vector<ClearanceThreshold> &policy);

} // namespace eou::io
