// Shared by `eou overlap` and `eou report`: the overlap options, reading the surveys and the
// model (lengths and the head-offset file: eou/io/overlap_inputs.hpp), and the overlap table
// (header lines with units and σ level).
#pragma once

#include "cli/app.hpp"
#include "cli/well_options.hpp"

#include "eou/io/overlap_inputs.hpp"
#include "eou/io/table.hpp"
#include "eou/overlap.hpp"

#include <CLI/CLI.hpp>

#include <memory>
#include <string>
#include <vector>

namespace eou::cli {

struct OverlapInputs {
    std::vector<std::string> surveys;
    std::string model, spacing, diameter, min_overlap, head_offsets;
    double confidence = 0.95;
    double sigma = 2.0;
    WellOptions well;
};

// Adds --survey (repeatable), --model, --spacing, --diameter, --min-overlap, --head-offsets,
// --confidence, --sigma and the well options. `with_survey_model` false: the caller owns
// --survey/--model (eou report) and --sigma.
void add_overlap_options(CLI::App &cmd, OverlapInputs &in, bool with_survey_model = true);

using io::HeadPosition;
using io::parse_length_option;
using io::read_head_offsets;

struct OverlapRun {
    OverlapOptions options;
    std::vector<OverlapPairResult> pairs; // verdicts, without rows (computed again as written)
    // The model, the surveys and each column's inputs, kept for the second pass of
    // write_overlap_table; each pair's p_below by row (8 B per common depth).
    std::unique_ptr<ToolModel> model;
    std::unique_ptr<WellTools> tools;
    std::vector<Survey> surveys;
    std::vector<OverlapColumnInput> inputs;
    std::vector<std::vector<double>> p_below;
    std::vector<std::string> header; // version, model, surveys, geometry, sigma, units
    std::string model_name;
};

// Reads everything and checks every adjacent pair. Throws InputError/ModelError on bad input,
// and NumericError when a cell of the table would not be finite. The columns are not held,
// only the surveys (stream_overlap_pair, overlap.hpp), and pairs have no rows;
// write_overlap_table computes them again as it writes.
OverlapRun run_overlap(const OverlapInputs &in, Context &ctx);

// Writes the table: one row per pair and common depth, formatted as they are written (no
// whole table of cells is built); `more_comments` follow the header's lines. Throws
// NumericError, before anything is written, when a number is not finite.
void write_overlap_table(std::ostream &out, const OverlapRun &run, io::Format format,
                         const std::vector<std::string> &more_comments = {});

// The rows of pair k of a run, computed again in order (p_below from the first pass).
void for_each_overlap_row(const OverlapRun &run, std::size_t k,
                          const std::function<void(const OverlapRow &)> &row);

// "PASS" / "FAIL at MD 7.5 m (P = 0.12 > 0.05)" / "FAIL: never overlaps (planned ...)".
std::string overlap_verdict(const OverlapRun &run, const OverlapPairResult &p);

} // namespace eou::cli
