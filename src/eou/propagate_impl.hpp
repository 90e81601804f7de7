// Internal to the engine (propagate*.cpp), not a public header: the per-term plan, the gyro
// clock and the Propagator's implementation state. docs/error-model.md §2.2–§2.7; the notation is
// in propagate.hpp. The engine is split by concern:
//   propagate_plan.cpp     -- model/well validation and the per-term plan (constructor)
//   propagate_weights.cpp  -- block geometry and weights per term kind (pointwise, formula, XCL,
//                             continuous gyro, carry / active range)
//   propagate_kernels.cpp  -- accumulation of the covariance by propagation mode (§2.5, §2.7, §4.8)
//   propagate.cpp          -- block loop, streaming window and the public API
#pragma once

#include "eou/formula.hpp"
#include "eou/propagate.hpp"
#include "eou/weighting.hpp"

#include <algorithm>
#include <cmath>
#include <optional>
#include <string>
#include <vector>

namespace eou {

namespace propagate_detail {


constexpr int kComponents = 6;

enum class Kind { Pointwise, Formula, Xclh, Xcla, Recurrence };

// Running state of one term (docs/error-model.md §2.7): everything the block loop changes.
// Propagator::next_newest saves and restores it whole (a copy of this base), so a field added
// here is covered, and a field that compute() changes must live here, or the rows of a
// followed survey stop being the batch rows (tests/unit/streaming_test.cpp).
struct PlanRunning {
    double acc[kComponents] = {0, 0, 0, 0, 0, 0}; // R: sum e e^T
    double s[3] = {0, 0, 0};                       // S/W/G: running sum of e
    // Continuous gyro state (docs/error-model.md §4.5, §4.8).
    double h = 0;
    double rw_s0 = 0, rw_h[3] = {0, 0, 0}, rw_m[6] = {0, 0, 0, 0, 0, 0}, rw_g[3] = {0, 0, 0};
    // Carry state (docs/error-model.md §4.6): weight frozen at the last crossing.
    bool above = false;
    double fwd = 0, fwi = 0, fwa = 0;
    bool warned = false;
};

struct Plan : PlanRunning {
    const ErrorTerm* term = nullptr;
    Kind kind = Kind::Pointwise;
    double sigma = 0;
    Propagation mode = Propagation::Systematic;
    bool random_including_k = false; // XCL: e* = e, C_K = sum_{k<=K} e e^T
    std::optional<Formula> f_depth, f_inc, f_azi, f_north, f_east, f_vert;
    // Sections (docs/error-model.md §4.6): S/W/G sums restart at each flagged station, the finished sum
    // going into acc as an independent source.
    bool split_sections = false;
    bool exact_rw = false;
};

// Stations [base, base + size) of the well: the whole well, or a streaming window.
struct WellWindow {
    const WellGeometry* g = nullptr;
    std::size_t base = 0;
    double md(std::size_t k) const { return g->md[k - base]; }
    double inc(std::size_t k) const { return g->inc[k - base]; }
    double azi(std::size_t k) const { return g->azi[k - base]; }
    double tvd(std::size_t k) const { return g->tvd[k - base]; }
    double time_h(std::size_t k) const { return g->time_h[k - base]; }
    std::size_t end() const { return base + g->md.size(); }
    bool has_time() const { return !g->time_h.empty(); }
};

inline void check_lengths(const WellGeometry& w) {
    const std::size_t n = w.md.size();
    if (w.inc.size() != n || w.azi.size() != n || w.tvd.size() != n ||
        (!w.time_h.empty() && w.time_h.size() != n))
        throw InternalError("well geometry arrays differ in length");
}

// docs/error-model.md §4.8: C = S0 Q Qᵀ − Q Hᵀ − H Qᵀ + M of the exact random walk at the
// running vector Q (the kernel at each station; Propagator::carried at Q = G after a leg).
inline void exact_rw_cov(const Plan& pl, const double Q[3], double c[6]) {
    const double s0 = pl.rw_s0;
    const double* H = pl.rw_h;
    const double* M = pl.rw_m;
    c[0] = s0 * Q[0] * Q[0] - 2 * Q[0] * H[0] + M[0];
    c[1] = s0 * Q[1] * Q[1] - 2 * Q[1] * H[1] + M[1];
    c[2] = s0 * Q[2] * Q[2] - 2 * Q[2] * H[2] + M[2];
    c[3] = s0 * Q[0] * Q[1] - Q[0] * H[1] - H[0] * Q[1] + M[3];
    c[4] = s0 * Q[0] * Q[2] - Q[0] * H[2] - H[0] * Q[2] + M[4];
    c[5] = s0 * Q[1] * Q[2] - Q[1] * H[2] - H[1] * Q[2] + M[5];
}

// Elapsed time and sections of continuous gyro terms (docs/error-model.md §4.5, §4.6).
class GyroClock {
public:
    GyroClock(const WellWindow& w, const GyroParameters& g, const TimeBase& tb)
        : well_(w), hybrid_(g.mode == GyroMode::Hybrid), init_inc_(g.init_inc) {
        if (tb.time_per_station) {
            per_station_ = *tb.time_per_station;
            source_ = Source::PerStation;
        } else if (tb.running_speed) {
            speed_ = *tb.running_speed;
            stop_ = tb.stop_time.value_or(g.stop_time);
            source_ = Source::Speed;
        } else if (w.has_time()) {
            source_ = Source::Stamps;
        } else if (g.running_speed) {
            speed_ = *g.running_speed;
            stop_ = tb.stop_time.value_or(g.stop_time);
            source_ = Source::Speed;
        }
    }
    bool has_time() const { return source_ != Source::None; }

    // Elapsed time of interval k (between stations k-1 and k), h.
    double dt(std::size_t k) const {
        switch (source_) {
        case Source::PerStation: return per_station_;
        case Source::Speed: return (well_.md(k) - well_.md(k - 1)) / speed_ + stop_;
        case Source::Stamps: return well_.time_h(k) - well_.time_h(k - 1);
        case Source::None: break;
        }
        return 0;
    }
    bool in_section(std::size_t k) const { return !hybrid_ || well_.inc(k) > init_inc_; }

    struct Step {
        bool in = false, fresh = false;
        double dt = 0, ibar = 0; // h, rad
    };
    Step step(std::size_t k) const {
        Step st;
        if (k == 0) {
            st.in = hybrid_ && in_section(0);
            st.fresh = st.in;
            return st;
        }
        st.in = in_section(k);
        if (!st.in) return st;
        const double i0 = well_.inc(k - 1), i1 = well_.inc(k);
        if (in_section(k - 1)) {
            st.dt = dt(k);
            st.ibar = 0.5 * (i0 + i1);
        } else {
            // Initialisation where the path crosses init_inc; linear in inclination along the
            // interval (the bracketing stations are usually a few metres apart).
            const double f = (init_inc_ - i0) / (i1 - i0);
            st.fresh = true;
            st.dt = (1.0 - std::clamp(f, 0.0, 1.0)) * dt(k);
            st.ibar = 0.5 * (init_inc_ + i1);
        }
        return st;
    }

private:
    enum class Source { None, PerStation, Speed, Stamps };
    const WellWindow& well_;
    bool hybrid_;
    double init_inc_;
    Source source_ = Source::None;
    double per_station_ = 0, speed_ = 1, stop_ = 0;
};

// Factor f of the accumulation (docs/error-model.md §4.5): 1 (xyz), 1/sin Ī (xy), 1/|cos Ī| (z).
inline double gyro_factor(GyroConfiguration c, double ibar) {
    switch (c) {
    case GyroConfiguration::XY: return 1.0 / std::sin(ibar);
    case GyroConfiguration::Z: return 1.0 / std::fabs(std::cos(ibar));
    case GyroConfiguration::XYZ: break;
    }
    return 1.0;
}

// One step of h (docs/error-model.md §4.5).
inline double gyro_step(const RecurrenceSpec& r, double h, double dt, double ibar) {
    const double f = gyro_factor(r.factor, ibar);
    if (r.type == RecurrenceType::Drift) return h + dt * f;
    return std::sqrt(h * h + dt * f * f);
}

inline std::string no_time_message(const ErrorTerm& t) {
    return format_location(t.where) + (t.where.file.empty() ? "" : ": ") + "term " + t.code +
           " accumulates gyro error with elapsed time, but no time source is given; expected a "
           "time_s survey column, --time-per-station SECONDS, --running-speed M_PER_H, or "
           "parameters.gyro.running_speed in the model";
}

// A well parameter no layer gives (what == nullptr: the gyro time source), with the first term
// that needs it.
struct MissingParameter {
    const char *what = nullptr, *flag = nullptr, *key = nullptr;
    const ErrorTerm* term = nullptr;
};

inline void note_missing(std::vector<MissingParameter>& m, const ErrorTerm& t, const char* what,
                         const char* flag, const char* key) {
    for (const MissingParameter& x : m)
        if ((x.what == nullptr) == (what == nullptr) && (!what || std::string(x.what) == what)) return;
    m.push_back({what, flag, key, &t});
}

inline std::string missing_parameter_message(const ErrorTerm& t, const char* what, const char* flag,
                                      const char* key) {
    return format_location(t.where) + (t.where.file.empty() ? "" : ": ") + "term " + t.code +
           " needs the " + what + ", which is not given; expected " + flag + " on the command " +
           "line, '# " + key + ": ...' in the survey, or '" + key +
           "' under parameters in the model";
}

// One message for every missing parameter: a single one keeps the one-term form; several are
// listed, each with the option, the survey key and the model key that may give it.
inline std::string missing_parameters_message(const std::vector<MissingParameter>& m) {
    if (m.size() == 1)
        return m[0].what ? missing_parameter_message(*m[0].term, m[0].what, m[0].flag, m[0].key)
                         : no_time_message(*m[0].term);
    const ErrorTerm& first = *m[0].term;
    std::string s = format_location(first.where) + (first.where.file.empty() ? "" : ": ") +
                    std::to_string(m.size()) + " well parameters are missing (none is given on "
                    "the command line, in the survey's '# key: value' lines or under parameters "
                    "in the model):";
    for (std::size_t i = 0; i < m.size(); ++i) {
        const MissingParameter& x = m[i];
        s += i ? "; " : " ";
        if (x.what)
            s += std::string("the ") + x.what + " (needed by term " + x.term->code + "): give " +
                 x.flag + ", '# " + x.key + ": ...' in the survey, or '" + x.key +
                 "' under parameters in the model";
        else
            s += "a time source (needed by term " + x.term->code + "): give a time_s survey "
                 "column, --time-per-station SECONDS, --running-speed M_PER_H, or "
                 "parameters.gyro.running_speed in the model";
    }
    for (const MissingParameter& x : m)
        if (x.key && (std::string(x.key) == "btotal_nT" || std::string(x.key) == "dip_deg" ||
                      std::string(x.key) == "declination_deg")) {
            s += "; the magnetic field, dip and declination may also come from --magnetic-model "
                 "wmm2025 with --latitude, --longitude and --date (docs/magnetic-reference.md)";
            break;
        }
    return s;
}

} // namespace propagate_detail

using namespace propagate_detail;

struct Propagator::Impl {
    WellGeometry own;   // streaming: the stations from cursor - 1 on
    WellWindow well;
    bool complete = true; // no more stations will be pushed
    PropagationOptions options;
    ModelParameters mp;
    GyroClock clock;
    WeightConstants consts;
    double declination = 0, convergence = 0, latitude = 0;
    double vertical_limit = 0;
    bool full_first_interval = false;
    std::vector<const ErrorTerm*> terms;
    std::vector<Plan> plans;
    FormulaVariables vars;
    std::vector<std::string> warnings;
    std::size_t cursor = 0;
    bool done = false;

    // Block work arrays (size block_size each).
    std::vector<double> md, dmd, tvd, inc, si, ci, sa, ca, sm, cm, mis;
    std::vector<double> h[3], l[3], pd[3], pfd[3], cp, cpf;
    std::vector<double> wd, q[3];
    std::vector<char> fresh; // station starts a new section (split_sections terms)
    std::vector<double> total[kComponents];
    std::vector<std::vector<double>> per_term; // [t * 6 + c][j]
    std::vector<std::vector<double>> term_vec; // [t * 3 + c][j], options.term_vectors only
    std::vector<std::vector<double>> incr_vec; // [t * 6 + c][j], random terms, options.term_vectors

    static bool random_vectors(const Plan& pl) {
        return pl.random_including_k || pl.mode == Propagation::Random;
    }
    static bool single_vector(const Plan& pl) {
        return !pl.random_including_k && pl.mode != Propagation::Random && !pl.exact_rw &&
               !pl.split_sections;
    }

    Impl(const ToolModel& model, const WellGeometry& w, const WellParameters& params,
         PropagationOptions opt, bool streaming);

    // Weights per term kind (propagate_weights.cpp).
    void load_geometry(std::size_t first, std::size_t count);
    StationBlock station_block(std::size_t count) const;
    void eval_formula(Plan& pl, std::size_t first, std::size_t count);
    void eval_xcl(const Plan& pl, std::size_t first, std::size_t count);
    void eval_recurrence(Plan& pl, std::size_t first, std::size_t count);
    double& cpf_tau(std::size_t j) { return tau[j]; }
    std::vector<double> tau;

    void eval_point(Weighting w, double pmd, double ptvd, double pinc, double pazi, double& owd,
                    double& owi, double& owa) const;
    void eval_formula_point(Plan& pl, double pmd, double ptvd, double pinc, double pazi,
                            double& owd, double& owi, double& owa);
    void apply_carry(Plan& pl, std::size_t first, std::size_t count);
    void apply_active_range(const Plan& pl, std::size_t count);

    // Block loop and streaming window (propagate.cpp).
    void push(const WellGeometry& more);
    bool next(Block& block);
    bool next_newest(Block& block);
    void compute(std::size_t first, std::size_t count); // stations [first, first + count)
    void expose(Block& block, std::size_t first, std::size_t count);

    // next_newest(): the running state of every plan, saved before the newest station is
    // computed and restored after, so that the station is computed again, now with its
    // successor, when next() reaches it.
    std::vector<PlanRunning> saved;
    bool newest_given = false; // station `cursor` was already yielded by next_newest()
    void save_state();
    void restore_state();

    // Accumulation kernels (propagate_kernels.cpp).
    void accumulate(Plan& pl, std::size_t count, double** out, double** vec = nullptr,
                    double** incr = nullptr);
    template <class Emit> void accumulate_exact_rw(Plan& pl, std::size_t count, Emit& emit);
    template <bool kSplit, bool kVec, class Emit>
    void accumulate_systematic(Plan& pl, std::size_t count, Emit& emit, double** vec);
};

} // namespace eou
