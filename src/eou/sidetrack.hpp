// Sidetracks (docs/survey-program.md §5): a well that follows its parent to the kick-off MD
// (KOP), then its own survey. Above the KOP its stations are the parent's, measured by the
// parent's legs; below it, its own legs. The result is one well that the façade (run.hpp) runs
// like any program, so every parent error source up to the KOP is in the sidetrack's covariance.
#pragma once

#include "eou/run.hpp"
#include "eou/survey.hpp"

#include <array>
#include <cstddef>
#include <string>
#include <vector>

namespace eou {

struct SidetrackWell {
    Survey survey;                 // parent stations above the KOP, the KOP, own stations below
    WellTools tools;               // parent legs cut at the KOP, then the sidetrack's legs
    std::size_t kop_index = 0;     // station number of the KOP in `survey`
    bool kop_interpolated = false; // the KOP is between two parent stations (minimum curvature)
    std::size_t own_dropped = 0;   // stations of the sidetrack survey at or above the KOP
};

// `kop_md` in m. `own_tools.legs` must all end below the KOP. Both surveys must use the same
// azimuth reference. InputError (naming the KOP, the leg or the file) on: a KOP outside the
// parent's stations, no sidetrack station below the KOP, a leg ending at or above it.
SidetrackWell make_sidetrack(const Survey& parent, const WellTools& parent_tools, double kop_md,
                             const Survey& own, const WellTools& own_tools,
                             const SourceLocation& kop_where);

// Two wells that share their first stations 0..last_shared — a parent and its sidetrack — and
// the covariances between their position errors (docs/survey-program.md §5): the cross
// covariance X(p, q) = Σ over shared sources of v_A(p) v_B(q)ᵀ and the relative covariance
// C_A(p) + C_B(q) − X − Xᵀ, for stations p of A and q of B at or below last_shared. Shared are
// the tie-on covariance, the G and W terms (matched by code), the S terms of the legs that
// measured shared stations, and the random errors of the shared stations (whose e vectors
// differ only at the last shared station, through the different next interval). Both wells
// are run in memory (O(stations × shared terms) memory).
class SharedWellPair {
public:
    // `last_shared` >= 1 (station 0 alone shares nothing but the tie-on and the G terms; use
    // the G-term rule of two separate wells there). The legs of both wells up to the last
    // shared station must be the same models (as make_sidetrack builds them).
    SharedWellPair(const WellTools& a_tools, const Survey& a, const WellTools& b_tools,
                   const Survey& b, std::size_t last_shared, const RunSettings& settings);

    const std::vector<StationRow>& rows_a() const { return rows_a_; }
    const std::vector<StationRow>& rows_b() const { return rows_b_; }
    std::size_t last_shared() const { return m_; }

    // X as a full 3×3 matrix, row-major N, E, V (A's error by B's error).
    std::array<double, 9> cross(std::size_t p, std::size_t q) const;
    Cov6 relative(std::size_t p, std::size_t q) const;

private:
    std::size_t m_ = 0;
    std::vector<StationRow> rows_a_, rows_b_;
    std::size_t pairs_ = 0;                  // shared vector sources
    std::vector<double> va_, vb_;            // [station * pairs_ * 3 + i * 3 + c]
    std::array<double, 9> fixed_{};          // tie-on + shared random sums Σ_{k<m}
    std::array<double, 9> rr_{}, rs_{}, sr_{}, ss_{}; // Σ a bᵀ at station m: e_A e_B, e_A e*, e* e_B, e* e*
};

// The "deepest common point" practice of the ISCWSA standard clearance set for a well and its
// sidetrack (docs/clearance.md §2.3): both wells' uncertainty is zero at the kick-off point and
// propagated from there, i.e. each well below the KOP is run as if it were tied on at the KOP
// with zero covariance (its direction there, its MD and TVD; the legs that measured its
// stations below the KOP). `parent` is well A (the reference), `side` its sidetrack B from
// make_sidetrack(parent, parent_tools, ...). rows_a: the KOP (a parent station or the point of
// its minimum-curvature arc), then A's stations below it; rows_b: the KOP, then B's own
// stations. Positions are those of the full wells (relative to their common tie-on; the KOP
// row's is B's KOP station), covariances those of the runs from the KOP (zero at the KOP).
struct KickOffPair {
    std::vector<StationRow> rows_a, rows_b;
    double kop_md = 0;
    std::vector<std::string> warnings; // of the four runs, in order
};
KickOffPair deepest_common_point(const WellTools& parent_tools, const Survey& parent,
                                 const SidetrackWell& side, const RunSettings& settings);

// The well of `s` from MD `kop` down, as deepest_common_point runs it: station 0 the KOP (MD
// kop, direction (inc, azi), time `t`), then the stations of `s` below the KOP; the tools of
// `tools` without the legs that measure none of those stations, tied on at `tie` (position)
// with zero covariance.
struct WellFromKop {
    Survey survey;
    WellTools tools;
};
WellFromKop well_from_kop(const WellTools& tools, const Survey& s, double kop, double inc,
                          double azi, double t, const StationRow& tie);

} // namespace eou
