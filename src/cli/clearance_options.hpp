// What `eou clearance` and `eou run --offset` share (docs/clearance.md, docs/cli.md "Following a
// survey"): the separation-rule options (--k, --sigma-pa, --surface-margin), the hole diameters,
// the SF policy file, the offsets' expansion (folders, globs) and the one loader that turns a
// survey CSV into a ClearanceWell (slot metadata, hole size, prepared with the well options).
#pragma once

#include "cli/well_options.hpp"

#include "eou/clearance.hpp"
#include "eou/survey.hpp"

#include <CLI/CLI.hpp>

#include <iosfwd>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace eou::cli {

// A status of the policy: SF < below gives it (the lowest threshold wins).
struct ClearanceThreshold {
    std::string name;
    double below = 0;
};

// "name: value" lines, '#' comments (docs/clearance.md §5), sorted by threshold; one must be
// named "stop". An empty path gives the default: stop 1.0, caution 1.5.
std::vector<ClearanceThreshold> read_clearance_policy(const std::string &path);
// The name of the lowest threshold above `sf`, "ok" when there is none.
std::string clearance_status(double sf, const std::vector<ClearanceThreshold> &policy);
// The "stop" threshold of a policy from read_clearance_policy.
double stop_threshold(const std::vector<ClearanceThreshold> &policy);
// "policy: stop if SF < 1; caution if SF < 1.5; ok otherwise; exit 1 if any SF < 1".
std::string clearance_policy_line(const std::vector<ClearanceThreshold> &policy);

// --k, --sigma-pa, --surface-margin and the hole diameters, as both commands take them.
struct ClearanceRuleOptions {
    double k = 3.5, sigma_pa = 0.5, surface_margin = 0.3;
    std::string reference_diameter, offset_diameter;
    void add_diameters(CLI::App &cmd);
    void add_rule(CLI::App &cmd);
    // The constants, range-checked (InputError naming the option), with scan 3-D and no step.
    ClearanceOptions options() const;
    // "k 3.5, sigma_pa 0.5 m (1 sigma), S_m 0.3 m"
    std::string parameters_text() const;
};

// The header lines naming the rule, the independent σ combination and the covariance.
std::string clearance_rule_line();
std::string independent_sigma_line();
std::string clearance_covariance_line();

// "8.5in", "216mm", "0.2159m" -> m. Bare numbers are rejected (the unit is not guessable).
std::optional<double> parse_diameter(const std::string &text);
// The value of metadata `key`, or null.
const std::string *survey_meta(const Survey &s, const std::string &key);
// Metadata `key` as metres; absent: 0 when not `required`, else the "no slot" InputError
// naming the survey file.
double meta_number(const Survey &s, const std::string &key, bool required);
// The slot (wellhead in the site frame): # slot_north_m, # slot_east_m, # slot_tvd_m (optional).
Vec3 survey_slot(const Survey &s);
// The diameter of a well (m): `cli_diameter` (the option `option`), else the survey's
// hole_diameter metadata; `source` (if not null) receives `option` or "metadata".
double hole_diameter(const Survey &s, const std::string &path, const std::string &cli_diameter,
                     const char *option, std::string *source = nullptr);

// Folders give their *.csv files (sorted); patterns with * ? [ are expanded (sorted).
std::vector<std::string> expand_offsets(const std::vector<std::string> &args);

struct LoadedWell {
    std::unique_ptr<ClearanceWell> well;
    std::vector<std::string> warnings;
    std::string diameter_source;
};

// The one place a survey becomes a ClearanceWell: read, prepare, slot, hole size.
LoadedWell load_clearance_well(const std::string &path, const ToolModel &model,
                               const WellOptions &well, const std::string &cli_diameter,
                               const char *diameter_option, std::istream &stdin_stream);

} // namespace eou::cli
