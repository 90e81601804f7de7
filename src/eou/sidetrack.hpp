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

} // namespace eou
