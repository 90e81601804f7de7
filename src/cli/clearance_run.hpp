// eou clearance as a call: the options of the command and, for callers that draw the result
// instead of writing the table (`eou report --offset`), everything the table is made of
// (docs/clearance.md). One code path: run_clearance is the command itself.
#pragma once

#include "cli/app.hpp"
#include "cli/clearance_options.hpp"
#include "cli/well_options.hpp"

#include "eou/clearance.hpp"
#include "eou/io/clearance_inputs.hpp"
#include "eou/io/table.hpp"

#include <cstddef>
#include <string>
#include <vector>

namespace eou::cli {

struct ClearanceOutcome;

// The rule's constants and the hole diameters (k, sigma_pa, surface_margin, reference_diameter,
// offset_diameter) are ClearanceRuleOptions, shared with `eou run --offset`.
struct ClearanceCliOptions : ClearanceRuleOptions {
    std::string reference;
    std::vector<std::string> offsets;
    std::string model, reference_model, offset_model;
    std::string reference_program, offset_program; // a well and its sidetrack
    double step = 0, sf_cutoff = 0;
    std::string scan = "3d", policy, output = "-", format = "csv", shard;
    bool correlated = false, independent = false, no_prune = false;
    unsigned jobs = 0;
    WellOptions well;
    // Not an option: when set, the outcome is stored here and no table is written.
    ClearanceOutcome *capture = nullptr;
};


struct ClearanceOffsetResult {
    ClearancePair pair;
    std::vector<std::string> warnings;
    std::string diameter_source;
    double radius = 0;
    std::size_t stations = 0;
    std::vector<Vec3> path; // site-frame N, E, TVD of the offset's stations (capture only)
};

struct ClearanceOutcome {
    io::Table table; // header lines and rows, as `eou clearance` writes them
    std::vector<std::string> offsets;
    std::vector<ClearanceOffsetResult> results;
    std::vector<ClearanceThreshold> policy; // ascending thresholds
    double stop = 1.0;
    bool below_stop = false;          // the command's exit 1
    std::vector<Vec3> reference_path; // site-frame stations of the reference
};

// The command: exit status as `eou clearance` (0, or 1 when an SF is below `stop`).
int run_clearance(const ClearanceCliOptions &o, Context &ctx);

// The policy's status of an SF: io::clearance_status.

} // namespace eou::cli
