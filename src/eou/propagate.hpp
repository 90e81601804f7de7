// Error propagation: error vectors and summation by propagation mode.
// docs/error-model.md §2.2 (P_k, F_k, Rev 5 first-station rule), §2.3 (e, e*),
// §2.4 (vertical singularity), §2.5 (R/S/W/G summation), §2.6 (XCL), §2.7 (O(N) algorithm).
//
// Notation -> identifiers: D_k -> md, ΔD_k -> dmd, u/h/l -> tangent/high-side/lateral triads,
// P_k·w = Pd·wD + cP·q and (P_k+F_k)·w = PFd·wD + cPF·q, with q = h·wI + l·(wA·sinI) (the
// sinI of the azimuth column is folded into the weight, so 1/sinI weights never divide by zero;
// at a singular station q is the singular vector v of §2.4, which is the same limit).
// Units: covariances m² (1σ), positions m, angles rad.
//
// Cost: O(stations × terms) time; memory O(block × terms) for the work arrays (no per-station
// allocation), plus the survey: whole, or a window of it when streaming.
#pragma once

#include "eou/model.hpp"
#include "eou/survey.hpp"

#include <array>
#include <cmath>
#include <cstddef>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace eou {

// Symmetric 3×3 covariance as six numbers, in the workbook order NN, EE, VV, NE, NV, EV.
struct Cov6 {
    double nn = 0, ee = 0, vv = 0, ne = 0, nv = 0, ev = 0;
};

inline bool is_finite(const Cov6& c) {
    return std::isfinite(c.nn + c.ee + c.vv + c.ne + c.nv + c.ev);
}

// Throws NumericError naming the station (`file`, `line`, MD in m, inclination in rad) and the
// likely cause: depths too large for squares in m², or a weighting function singular at this
// inclination. `what` names the covariance ("the covariance", "the covariance of model X").
[[noreturn]] void throw_non_finite(const std::string& file, int line, double md, double inc,
                                   const char* what);

// never a NaN or Inf in an output. Called once per station in the output loops, so
// the check is inline and nothing is built unless it fails.
inline void require_finite(const Cov6& c, const std::string& file, int line, double md,
                           double inc, const char* what = "the covariance") {
    if (!is_finite(c)) throw_non_finite(file, line, md, inc, what);
}

// One covariance per station, structure of arrays.
struct CovarianceTable {
    std::vector<double> nn, ee, vv, ne, nv, ev;
    void assign(std::size_t n) {
        for (auto* v : {&nn, &ee, &vv, &ne, &nv, &ev}) v->assign(n, 0.0);
    }
    std::size_t size() const { return nn.size(); }
    Cov6 at(std::size_t k) const { return {nn[k], ee[k], vv[k], ne[k], nv[k], ev[k]}; }
};

// The survey as the engine sees it: internal units, true-north NEV azimuths.
struct WellGeometry {
    std::vector<double> md;       // m
    std::vector<double> inc;      // rad
    std::vector<double> azi;      // rad, NEV-frame (true) azimuth
    std::vector<double> tvd;      // m, TVD used by depth-dependent weights (DSTG, formulas)
    std::vector<double> time_h;   // h, elapsed time at each station (optional: empty)
};

// Time base of continuous gyro terms (docs/error-model.md §4.5). Precedence: time_per_station, then
// running_speed given here (command line), then the survey's time stamps (WellGeometry::time_h),
// then the model's gyro.running_speed (+ stop_time). A continuous term with none of them is a
// ModelError, never a zero.
struct TimeBase {
    std::optional<double> time_per_station; // h between consecutive stations
    std::optional<double> running_speed;    // m/h, overrides the model's
    std::optional<double> stop_time;        // h added to every running-speed interval
};

struct PropagationOptions {
    bool per_term = false;
    std::size_t block_size = 256;
    TimeBase time;
    // Last, so that aggregate initialisers {per_term, block_size, time} keep working.
    // Also expose the running error vector e_K (NEV, m, 1σ source) of each single-vector term
    // (S/W/G propagation without section splitting or exact random walk), so that callers can
    // form cross-well covariances of globally correlated terms (eou overlap). Off: no cost.
    bool term_vectors = false;
    // Stations at index >= measured_count carry no error of their own (zero weights): a leg of
    // a survey program is propagated over its stations plus the first station of the next leg,
    // whose interval completes the F term of the leg's last station (docs/error-model.md §1.5).
    std::size_t measured_count = static_cast<std::size_t>(-1);
};

// What a term has accumulated once every station of a leg is processed: the constant it adds
// to every later station of the well (docs/error-model.md §2.5, §2.7). `vec` is the running sum
// of e (S/W/G single-vector terms; has_vec false otherwise).
struct CarriedTerm {
    Cov6 cov;
    std::array<double, 3> vec{0, 0, 0};
    bool has_vec = false;
};

// Streaming propagator: computes the covariance block by block (stations in order). The
// model is validated against the well parameters at construction (ModelError when a term
// needs a parameter that is not given).
class Propagator {
public:
    Propagator(const ToolModel& model, const WellGeometry& well, const WellParameters& params,
               PropagationOptions options = {});

    // Streaming: `first` holds the first stations of the well (at least the tie-on); further
    // stations follow with push(), and finish() says there are no more. next() then yields
    // every station whose successor is known (all of them after finish()). Memory O(chunk);
    // results are bit-identical to the whole-well constructor.
    struct Streaming {};
    Propagator(const ToolModel& model, const WellGeometry& first, const WellParameters& params,
               PropagationOptions options, Streaming);
    void push(const WellGeometry& more);
    void finish();
    // finish(), and stations at index >= measured_count (counted from this propagator's station
    // 0) carry no error (PropagationOptions::measured_count): the end of a survey-program leg.
    void finish(std::size_t measured_count);
    ~Propagator();
    Propagator(const Propagator&) = delete;
    Propagator& operator=(const Propagator&) = delete;

    // The enabled terms, in model order (per-term output order).
    const std::vector<const ErrorTerm*>& terms() const;

    struct Block {
        std::size_t first = 0, count = 0;
        // total[c][j]: component c (NN, EE, VV, NE, NV, EV) of station first + j.
        std::array<const double*, 6> total{};
        Cov6 total_at(std::size_t j) const {
            return {total[0][j], total[1][j], total[2][j], total[3][j], total[4][j], total[5][j]};
        }
        // per_term[t][c][j], only when options.per_term.
        std::vector<std::array<const double*, 6>> per_term;
        // Every term's covariance at station first + j (per-term order), only when
        // options.per_term.
        std::vector<Cov6> per_term_at(std::size_t j) const {
            std::vector<Cov6> out;
            out.reserve(per_term.size());
            for (const auto& pt : per_term)
                out.push_back({pt[0][j], pt[1][j], pt[2][j], pt[3][j], pt[4][j], pt[5][j]});
            return out;
        }
        // term_vector[t][c][j]: component c (N, E, V) of e for station first + j, only when
        // options.term_vectors; all three null for terms that are not one vector (random,
        // XCL, section-split or exact random-walk terms), see has_term_vector().
        std::vector<std::array<const double*, 3>> term_vector;
        // increments[t][c][j], only when options.term_vectors, for random terms (mode R and
        // XCL): components 0-2 the N, E, V of e*_K (the station's error as it moves the station
        // itself), 3-5 those of e_K (as it moves every later station, docs/error-model.md §2.3);
        // XCL terms have e* = e. All six null for other terms. Pairs of wells that share stations
        // (a parent and its sidetrack) need them for the shared random sources.
        std::vector<std::array<const double*, 6>> increments;
    };

    // True when term t's covariance is e eᵀ of one vector exposed by options.term_vectors.
    bool has_term_vector(std::size_t t) const;

    // Computes the next block; false when every station has been produced.
    bool next(Block& block);

    // Survey programs (docs/error-model.md §2.5): the running vector of a W/G term starts from
    // the sum of e over the earlier legs of the well, so that one physical error seen by several
    // tools stays one source. Only for single-vector terms (has_term_vector), before next().
    void start_vector(std::size_t t, const std::array<double, 3>& v);
    // After next() has returned false: term t's contribution to every later station.
    CarriedTerm carried(std::size_t t) const;
    // Streaming, for following a survey as it is drilled: once next() has produced every
    // station but the newest (the last one pushed), yields that station alone (count 1),
    // before its successor is known. Its row is final and bit-identical to the whole-well
    // result: the covariance at K needs stations <= K only (docs/error-model.md §2.3, §2.5;
    // see propagate.cpp). next() does not yield it again. False when next() still has
    // stations to give or the newest was given already; after finish(), the same as next().
    bool next_newest(Block& block);

    // Warnings collected so far (e.g. formula values replaced by 0 at singular stations).
    const std::vector<std::string>& warnings() const;

private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

struct PropagationResult {
    CovarianceTable total;
    std::vector<std::string> term_codes;
    std::vector<CovarianceTable> per_term; // when requested
    std::vector<std::string> warnings;
};

// Accumulated azimuth weight h_k of a continuous gyro term (GXY/GXYZ/GZ-GD/GRW, docs/error-model.md §4.5) at
// every station, in h (drift) or √h (random walk): the 1σ azimuth error is σ·h_k (rad when σ is
// in rad/h or rad/√h). Hybrid tools restart h at each continuous section (docs/error-model.md §4.6); h = 0 on
// stationary stations. Throws ModelError when no time source is available.
std::vector<double> gyro_accumulated_weight(const ToolModel& model, const ErrorTerm& term,
                                            const WellGeometry& well, const TimeBase& time = {});

// True when the term's covariance is e eᵀ of one running vector (S/W/G
// propagation without section splitting or exact random walk): what Propagator::has_term_vector
// says once constructed.
bool term_is_single_vector(const ErrorTerm& term);

// Runs a Propagator to the end and collects the tables.
PropagationResult propagate(const ToolModel& model, const WellGeometry& well,
                            const WellParameters& params, PropagationOptions options = {});

} // namespace eou
