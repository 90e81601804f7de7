// Options shared by the commands that judge a measured hole against tolerances (`eou compare`,
// `eou report`, `eou overlap`, `eou batch`): --policy, and the design the as-built deviation is
// measured from (--design, --head-offset). docs/cli.md "Tolerances" states the rules.
#pragma once

#include "cli/well_options.hpp"

#include "eou/tolerance.hpp"

#include <CLI/CLI.hpp>

#include <string>
#include <vector>

namespace eou::cli {

struct ToleranceOptions {
    std::string policy = "as-built";
    std::vector<std::string> designs, head_offsets;

    // `with_design` false: --policy only (batch: the design is vertical below each hole's top).
    void add(CLI::App& cmd, bool with_design = true);
    TolerancePolicy parsed_policy() const;
    // One design per survey: every --design / --head-offset is given once (for every survey)
    // or once per survey. Throws eou::Error naming the option otherwise, InputError on a bad
    // design file.
    std::vector<DesignReference> design_references(std::size_t surveys, const WellOptions& well,
                                                   std::istream& in) const;
};

} // namespace eou::cli
