// What `eou clearance` and `eou run --offset` share (docs/clearance.md, docs/cli.md "Following a
// survey"): the separation-rule options (--k, --sigma-pa, --surface-margin), the hole diameters,
// the SF policy file, the offsets' expansion (folders, globs) and the one loader that turns a
// survey CSV into a ClearanceWell (slot metadata, hole size, prepared with the well options).
#pragma once

#include "cli/well_options.hpp"

#include "eou/clearance.hpp"
#include "eou/io/clearance_inputs.hpp"
#include "eou/survey.hpp"

#include <CLI/CLI.hpp>

#include <iosfwd>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace eou::cli {

// The policy (docs/clearance.md §5): io::read_clearance_policy, io::clearance_status and
// io::clearance_stop (io/clearance_inputs.hpp, shared with the Python module).
using ClearanceThreshold = io::ClearanceThreshold;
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

// Folders give their *.csv surveys and *.program.yaml (.yml) programs (sorted); patterns with
// * ? [ are expanded (sorted). `from_pattern` (optional): for each file, the folder or pattern
// it came from ("" if named).
std::vector<std::string> expand_offsets(const std::vector<std::string> &args,
                                        std::vector<std::string> *from_pattern = nullptr);

struct LoadedWell {
    std::unique_ptr<ClearanceWell> well;
    std::vector<std::string> warnings;
    std::string diameter_source;
};

// The one place a survey becomes a ClearanceWell: read, then io::clearance_well (prepare, slot,
// hole size). `program_well`: a program's well: block, below the survey's metadata.
LoadedWell load_clearance_well(const std::string &path, const ToolModel &model,
                               const WellOptions &well, const std::string &cli_diameter,
                               const char *diameter_option, std::istream &stdin_stream,
                               const WellParameters *program_well = nullptr);

} // namespace eou::cli
