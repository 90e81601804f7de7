// Internal to the façade (run.cpp), not installed: propagation of a survey program with several
// legs. docs/survey-program.md §2; docs/error-model.md §1.5, §2.5, §2.7.
//
// Each leg is one streaming Propagator over its own stations, from the previous leg's last
// station (its tie-on, no error) to the first station of the next leg (masked: it only completes
// the F term of the leg's last station). What a finished leg leaves behind is constant for every
// later station (Propagator::carried): R and S terms their covariance, W and G terms their
// running vector, which the next leg that has the same code starts from (Propagator::
// start_vector), so one physical error seen by several tools stays one source. Cost: one
// propagation over the well plus O(legs × terms) at the leg boundaries; memory O(block × terms).
#pragma once

#include "eou/propagate.hpp"
#include "eou/run.hpp"

#include <cstddef>
#include <functional>
#include <optional>
#include <string>
#include <vector>

namespace eou {

class LegRunner {
public:
    // `line_of(k)`: the source line of station k (0 unknown), for messages; `source`: the
    // survey's name. `explicit_params`: the resolved well parameters before any model default.
    LegRunner(const WellTools& tools, const WellParameters& explicit_params,
              const PropagationOptions& options, std::string source,
              std::function<int(std::size_t)> line_of);

    void push(const WellGeometry& more); // the next stations of the well, in order
    void finish();                       // no more stations

    // The next block (global station numbers); false when more stations are needed or all are
    // produced. leg(): the leg of the block's stations. `newest`: also give the newest station
    // before its successor is known (Propagator::next_newest; following a live survey).
    bool next(Propagator::Block& out, bool newest = false);
    std::size_t leg() const { return leg_; }
    bool exhausted() const { return done_; }

    const std::vector<const ErrorTerm*>& terms() const { return term_ptrs_; }
    std::size_t term_leg(std::size_t s) const { return sources_[s].leg; }
    bool has_term_vector(std::size_t s) const { return sources_[s].single_vector; }
    const std::vector<std::string>& warnings() const { return warnings_; }

private:
    struct Source {
        const ErrorTerm* term = nullptr;
        std::size_t leg = 0;       // WellRun::kWholeWell for W and G terms
        bool single_vector = true; // in every leg that has it
        CarriedTerm carried;       // what it adds after its leg(s)
        bool started = false;      // some leg has contributed
    };

    void start_leg();
    void route();
    void end_leg();
    double md_at(std::size_t k) const { return buf_.md[k - buf_base_]; }
    // [from, to) of the buffer, in slice_ (its storage reused: no fresh pages per chunk)
    const WellGeometry& slice(std::size_t from, std::size_t to);
    [[noreturn]] void fail(std::size_t k, const std::string& what) const;

    const WellTools& tools_;
    WellParameters explicit_;
    PropagationOptions options_;
    std::string source_;
    std::function<int(std::size_t)> line_of_;

    std::vector<Source> sources_;
    std::vector<const ErrorTerm*> term_ptrs_;
    std::vector<std::vector<std::size_t>> leg_sources_; // [leg][local term] -> source

    WellGeometry buf_;          // stations [buf_base_, buf_base_ + size) not yet dropped
    WellGeometry slice_;        // what slice() gives, until its next call
    std::size_t buf_base_ = 0;
    bool input_done_ = false;

    std::optional<Propagator> prop_;
    std::size_t leg_ = 0;
    std::size_t prop_base_ = 0;  // global number of the leg propagator's station 0
    std::size_t fed_end_ = 0;    // stations [prop_base_, fed_end_) are in the propagator
    bool closed_ = false;        // the leg's end (masked station) is known and pushed
    std::size_t leg_end_ = 0;    // global number of the masked station (first of the next leg)
    bool done_ = false;

    Cov6 constant_;               // sources not live in this leg
    bool has_constant_ = false;
    std::vector<char> live_;      // [source] live in this leg
    std::vector<double> total_[6];
    std::vector<std::vector<double>> per_term_; // [source * 6 + c][j]
    std::vector<std::vector<double>> vec_;      // [source * 3 + c][j]
    std::vector<std::vector<double>> incr_;     // [source * 6 + c][j], random sources
    std::vector<std::string> warnings_;
};

} // namespace eou
