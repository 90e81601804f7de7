// Model × survey comparison against position tolerances (`eou compare`).
// Runs each well through the façade of `eou run` (run.hpp), so every number equals run's:
// K·sqrt(C_NN), K·sqrt(C_EE), K·sqrt(C_VV), K·(horizontal semi-major) in m. Tolerances are judged
// by ToleranceCheck (tolerance.hpp) under CompareOptions::policy: by default as-built, each
// survey being a measured hole judged against its design (CompareOptions::designs).
#pragma once

#include "eou/for_each.hpp"

#include "eou/model.hpp"
#include "eou/propagate.hpp"
#include "eou/run.hpp"
#include "eou/survey.hpp"
#include "eou/tolerance.hpp"

#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace eou {

struct CompareOptions {
    double sigma = 2.0; // K
    HorizontalMetric metric = HorizontalMetric::SemiMajor;
    TolerancePolicy policy = TolerancePolicy::AsBuilt;
    std::vector<DesignReference> designs; // empty (vertical below each head) or one per survey
    bool budget = false;
    WellParameters cli;  // command-line well parameters
    TimeBase time;
};

struct CompareRow {
    std::string model, survey;
    std::size_t model_index = 0, survey_index = 0;
    double td = 0;                         // m, MD of the last station
    double n = 0, e = 0, tvd = 0, horiz = 0; // K-sigma at TD, m
    double worst = 0;                      // max over stations and tolerances of value/limit
    std::string worst_tolerance;
    std::optional<double> first_exceeded_md; // m
    // Stations outside the model's validity (validity.hpp): any one fails the row.
    std::size_t outside_validity = 0;
    std::optional<double> first_outside_md; // m
    std::uint8_t outside_flags = 0;         // ValidityBit union
    bool pass = true;
    std::vector<std::pair<std::string, double>> budget; // term, share of C_NN + C_EE at TD
    std::vector<std::string> warnings;
};

// One row. `model_name`/`survey_name` are labels for the row. `tools`: one model or a survey
// program (docs/survey-program.md); budget terms of a program with several legs are labelled
// CODE@legN (R and S terms) or CODE (W and G terms, one per well).
CompareRow compare_one(const WellTools& tools, const Survey& survey,
                       const std::vector<Tolerance>& tolerances, const CompareOptions& options,
                       const DesignReference& design = vertical_design());
CompareRow compare_one(const ToolModel& model, const Survey& survey,
                       const std::vector<Tolerance>& tolerances, const CompareOptions& options,
                       const DesignReference& design = vertical_design());

// Every model × survey, rows sorted best first (PASS before FAIL, then lower worst
// utilisation, then input order). The model × survey pairs run through `for_each` (the library
// starts no threads; results do not depend on the executor).
std::vector<CompareRow> compare_all(const std::vector<ToolModel>& models,
                                    const std::vector<std::string>& model_labels,
                                    const std::vector<Survey>& surveys,
                                    const std::vector<Tolerance>& tolerances,
                                    const CompareOptions& options,
                                    const ForEach& for_each = for_each_in_order);
// The same over survey programs (or any WellTools).
std::vector<CompareRow> compare_all(const std::vector<WellTools>& tools,
                                    const std::vector<std::string>& labels,
                                    const std::vector<Survey>& surveys,
                                    const std::vector<Tolerance>& tolerances,
                                    const CompareOptions& options,
                                    const ForEach& for_each = for_each_in_order);

} // namespace eou
