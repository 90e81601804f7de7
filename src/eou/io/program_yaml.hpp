// Survey program files (docs/survey-program.md §3): the legs of a well (a tool model per MD
// range), its well parameters and tie-on, and the survey they apply to. Also the `--leg
// MODEL:TO_MD` form of the command line. This reader parses; the models are loaded and the legs
// validated against the survey by the caller and the façade (run.hpp).
#pragma once

#include "eou/error.hpp"
#include "eou/run.hpp"
#include "eou/survey.hpp"

#include <optional>
#include <string>
#include <vector>

namespace eou::io {

struct ProgramLegSpec {
    std::string model;             // path, resolved relative to the program file
    std::optional<double> to_md;   // in the survey's depth unit; unset: to the end
    bool to_md_given = true;       // false: set by the survey's leg column (by name)
    std::string name;              // may be empty
    SourceLocation where;          // the leg's line in the program, or the --leg option
};

struct ProgramFile {
    std::string file;              // where it was read from ("" for --leg)
    std::string name;
    std::string survey;            // resolved path; empty when not given
    WellParameters well;           // the well: block
    TieOn tie_on;                  // tie_on: block (m, m²)
    std::vector<ProgramLegSpec> legs;
    // A sidetrack (docs/survey-program.md §5): the parent program (resolved path) and the
    // kick-off MD in the survey's depth unit.
    std::string parent;
    std::optional<double> kop_md;
    SourceLocation parent_where, kop_where;
};

// Throws InputError (file:line:col) on a syntax error, an unknown key, a missing or non-numeric
// value, no legs, `to_md: end` before the last leg, or to_md not strictly increasing.
ProgramFile read_program_file(const std::string& path);
ProgramFile read_program_string(const std::string& text, const std::string& name,
                                const std::string& base_dir);

// "MODEL:TO_MD" or "MODEL:end" (`--leg`; the model path may itself contain ':' — the last one
// separates). `index` numbers the option in messages.
ProgramLegSpec parse_leg_option(const std::string& text, std::size_t index);

// Checks a list of legs as read (to_md increasing, `end` last); throws InputError.
void check_program_legs(const std::vector<ProgramLegSpec>& legs);

} // namespace eou::io
