// Column overlap of neighbouring soil-mixing / secant-pile columns (thesis §1.1).
//
// Notation -> identifiers: r = diameter/2; d = horizontal centre-to-centre distance of a pair;
// chord (overlap) width w(d) = 2·sqrt(r² − (d/2)²) for d < 2r, 0 otherwise (two equal circles);
// d_max = 2·sqrt(r² − (w_min/2)²) is the distance at which w(d_max) = w_min (min_overlap).
// Relative covariance of the pair (B − A, horizontal N/E):
//   C_rel = C_A + C_B − Σ_{G terms} (e_A e_Bᵀ + e_B e_Aᵀ)
//         = Σ_{R,S,W terms} (C_A,i + C_B,i) + Σ_{G terms} (e_A − e_B)(e_A − e_B)ᵀ,
// i.e. global (G) terms are one error source shared by both wells and cancel in the difference;
// random, systematic and well-by-well terms of different wells are independent (docs/error-model.md §2.5).
// P(w < w_min) = P(|X| > d_max) for X ~ N(measured offset, C_rel), integrated exactly (1-D
// quadrature of the 2-D Gaussian over the disc, see probability_outside_disc).
// Units: m, m² (1σ), probabilities in [0, 1].
#pragma once

#include "eou/model.hpp"
#include "eou/propagate.hpp"
#include "eou/run.hpp"

#include <cstddef>
#include <functional>
#include <optional>
#include <string>
#include <vector>

namespace eou {

// Horizontal 2×2 covariance (m²).
struct Cov2 {
    double nn = 0, ee = 0, ne = 0;
};

// One column: plan positions of its centre line and what the pair covariance needs.
struct OverlapColumn {
    std::string name;
    double head_north = 0, head_east = 0;  // m, planned head position
    std::vector<double> md, north, east;   // m; north/east absolute (head + survey offset)
    std::vector<Cov2> total;               // 1σ horizontal covariance of the column itself
    std::vector<std::string> global_codes; // G terms carried as vectors
    std::vector<std::vector<double>> global_n, global_e; // [g][station] e_K, m
    std::vector<std::string> global_not_cancelled;       // G terms not a single vector
};

// Runs `tools` along `survey` (run_well's pipeline, run.hpp, with per-term vectors of the G
// terms via PropagationOptions::term_vectors, which make_overlap_column sets). G terms that are
// not one vector per station (section-split or exact random-walk terms) cannot be cancelled
// exactly; they are listed in global_not_cancelled and treated as independent (conservative).
// Preparation and propagation warnings are returned in `warnings`.
OverlapColumn make_overlap_column(const WellTools &tools, const Survey &survey,
                                  const RunSettings &settings, std::string name,
                                  double head_north, double head_east,
                                  std::vector<std::string> *warnings = nullptr);

// w(d) for two circles of equal diameter (m); 0 when d >= diameter.
double chord_width(double distance, double diameter);

// d_max with w(d_max) = min_overlap; requires 0 <= min_overlap < diameter.
double max_centre_distance(double diameter, double min_overlap);

// Relative covariance of (b − a) at stations ia (of a) and ib (of b). Both columns must come
// from the same model (G terms matched by code).
Cov2 relative_covariance(const OverlapColumn &a, std::size_t ia, const OverlapColumn &b,
                         std::size_t ib);

// P(|X| > radius) for a 2-D Gaussian X with mean (mn, me) and covariance c (m, m²); radius > 0.
// Exact up to the quadrature tolerance (absolute error < 1e-12): in the principal frame of c,
// P = P(|x1| > R) + ∫_{−R}^{R} φ1(x1) [Q((c(x1) − m2)/s2) + Φ((−c(x1) − m2)/s2)] dx1,
// c(x1) = sqrt(R² − x1²), x1 = R·sinθ (smooth integrand), adaptive Simpson over θ, with x1 the
// axis of smaller variance restricted to m1 ± 12 s1. Degenerate covariances are exact limits.
double probability_outside_disc(double mean_n, double mean_e, const Cov2 &c, double radius);

struct OverlapOptions {
    double diameter = 0;    // m
    double min_overlap = 0; // m
    double confidence = 0.95;
    double sigma = 2.0; // K of the reported sigma_* columns
};

struct OverlapRow {
    double md = 0;               // m
    double planned_distance = 0; // m, head to head
    double distance = 0;         // m, measured centres in plan
    double planned_overlap = 0;  // m, w(planned_distance)
    double overlap = 0;          // m, w(distance)
    double sigma_distance = 0; // m, K·sqrt(uᵀ C_rel u), u = unit offset (K·sqrt(trace/2) at d=0)
    std::optional<double> sigma_overlap; // m, K·(d/w)·σ_d (first order); none when w = 0
    Cov2 rel;                            // m², 1σ
    double p_below = 0;                  // P(w < min_overlap)
};

struct OverlapPairResult {
    std::size_t a = 0, b = 0; // column indices
    std::vector<OverlapRow> rows;          // empty from stream_overlap_pair
    std::optional<std::size_t> first_fail; // row index of the first p_below > 1 − confidence
    OverlapRow first_fail_row;             // that row (when first_fail)
    std::size_t row_count = 0;             // rows (common depths)
    double planned_distance = 0;           // m, head to head
    double max_p_below = 0;
    double min_overlap_seen = 0; // m, smallest measured overlap
    bool never_overlaps = false; // planned distance >= diameter
    bool pass = true;
};

// Evaluates the pair at the measured depths common to both columns (|ΔMD| <= 1 mm); throws
// InputError when there is none.
OverlapPairResult check_overlap_pair(const OverlapColumn &a, std::size_t ia_index,
                                     const OverlapColumn &b, std::size_t ib_index,
                                     const OverlapOptions &options);

// One column of stream_overlap_pair: its tools (not owned) along its survey (in memory, not
// owned), what make_overlap_column takes.
struct OverlapColumnInput {
    const WellTools *tools = nullptr;
    const Survey *survey = nullptr;
    RunSettings settings;
    std::string name;
    double head_north = 0, head_east = 0; // m
};

// check_overlap_pair over make_overlap_column's columns without holding them: both columns run
// block by block (WellRun over SurveyStations) and are merged on MD as the blocks come; each row
// goes to `row` (when set) and none is kept (result.rows empty; first_fail_row, row_count set).
// The rows are bit-identical to check_overlap_pair's. `p_below` empty: filled with every row's
// p_below; given (a second pass over the same inputs): p_below taken from it, not integrated
// again. Both columns run to their end (their warnings complete, into warnings_a/_b when set;
// the G terms not cancelled into not_cancelled_a). Throws what those functions throw.
OverlapPairResult stream_overlap_pair(const OverlapColumnInput &a, std::size_t a_index,
                                      const OverlapColumnInput &b, std::size_t b_index,
                                      const OverlapOptions &options,
                                      const std::function<void(const OverlapRow &)> &row,
                                      std::vector<double> &p_below,
                                      std::vector<std::string> *warnings_a = nullptr,
                                      std::vector<std::string> *warnings_b = nullptr,
                                      std::vector<std::string> *not_cancelled_a = nullptr);

} // namespace eou
