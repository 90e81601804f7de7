// Well-to-well clearance: the ISCWSA separation rule (docs/clearance.md; ISCWSA Collision
// Avoidance work group, Sawaryn et al., SPE Drilling & Completion 2019).
//
// Notation -> identifiers (docs/clearance.md §2): p reference point, q offset point (closest in
// 3-D, or in the horizontal / normal plane of p), D = |q − p| -> distance, u = (q − p)/D,
// PCR = √(uᵀ C u) -> ref_pcr / offset_pcr, R hole radii, S_m -> surface_margin, σ_pa ->
// sigma_pa, k -> k;
//   SF   = (D − R_ref − R_off − S_m) / (k · √(σ_S² + σ_pa²))
//   MASD = k · √(σ_S² + σ_pa²) + R_ref + R_off + S_m,    separation = D − MASD,
// σ_S² = PCR_ref² + PCR_off² (independent wells) or uᵀ C_rel u with
// C_rel = C_ref + C_off − Σ_G (v_ref v_offᵀ + v_off v_refᵀ) (shared global terms).
// Offset paths between stations: minimum curvature (docs/error-model.md §1.3), clamped to the
// first and last station. The covariance at a point between stations is the covariance that
// point would have as a station inserted into the survey (docs/clearance.md §3).
// Units: m, rad; covariances 1σ, m².
#pragma once

#include "eou/model.hpp"
#include "eou/propagate.hpp"
#include "eou/station_row.hpp"
#include "eou/well.hpp"

#include <array>
#include <cstddef>
#include <functional>
#include <memory>
#include <string>
#include <utility>
#include <vector>

namespace eou {

class SharedWellPair;
struct SidetrackWell;
struct WellTools;
struct RunSettings;

using Vec3 = std::array<double, 3>; // N, E, V (m)

enum class ScanMode { ThreeD, Horizontal, NormalPlane };

struct ClearanceOptions {
    double k = 3.5;              // confidence scaling factor
    double sigma_pa = 0.5;       // m, project-ahead uncertainty (1σ)
    double surface_margin = 0.3; // m
    ScanMode scan = ScanMode::ThreeD;
    double step = 0.0;       // m; > 0: also evaluate the reference every `step` of MD
    bool correlated = false; // σ_S from C_rel (shared G terms removed)
    // > 0: an offset whose SF is provably ≥ sf_cutoff at every reference point (lower bound
    // from bounding boxes, docs/clearance.md §7) is summarised without rows. Pairs that are
    // evaluated are evaluated exactly, so the summary does not depend on whether pruning ran.
    double sf_cutoff = 0.0;
    bool prune = true; // false: evaluate every pair (tests compare both)
};

// A point on a path: MD, direction, position in the site frame and the index of the segment
// [k, k+1] it lies in (k = last station index when it is a station).
struct PathPoint {
    double md = 0, inc = 0, azi = 0;
    Vec3 r{};
    std::size_t segment = 0;
    bool at_station = false;
};

// Engine adapter: every call into the propagation engine is in this one function, so the
// engine entry point can change without touching the clearance maths.
struct EngineOutput {
    CovarianceTable total;
    std::vector<CovarianceTable> per_term;               // when requested
    std::vector<std::array<std::vector<double>, 3>> vec; // [t] N/E/V of e_K, vector terms only
    std::vector<bool> has_vector;
    std::vector<const ErrorTerm *> terms;
};
EngineOutput run_engine(const ToolModel &model, const WellGeometry &geometry,
                        const WellParameters &params, const TimeBase &time, bool detail);

// One well in the common site frame: path, hole size and its uncertainty along the path.
class ClearanceWell {
public:
    // `slot` is the wellhead in the site frame (north, east, TVD of the survey datum).
    ClearanceWell(std::string name, const ToolModel &model, PreparedWell well, TimeBase time,
                  Vec3 slot, double hole_diameter);
    ~ClearanceWell();
    ClearanceWell(ClearanceWell &&) noexcept;
    ClearanceWell &operator=(ClearanceWell &&) noexcept;

    const std::string &name() const { return name_; }
    std::size_t size() const { return md_.size(); }
    double hole_radius() const { return hole_radius_; }
    double md(std::size_t k) const { return md_[k]; }
    Vec3 position(std::size_t k) const { return {n_[k], e_[k], v_[k]}; }
    const ToolModel &model() const { return *model_; }

    // The point at `md` (clamped to [first, last] station).
    PathPoint point_at(double md) const;
    // The point on segment k at MD `md` (k + 1 < size()).
    PathPoint point_on(std::size_t k, double md) const;

    // 1σ NEV covariance at `pt` (a station, or as if `pt` were a station inserted into the
    // survey); `g` receives the error vectors of the G terms in `g_codes` order (zero when
    // absent). Computes the per-term state on first use (not thread-safe for one object).
    Cov6 covariance(const PathPoint &pt, std::vector<Vec3> *g = nullptr) const;
    // Same, by re-propagating the survey up to the point (the definition; O(stations)).
    Cov6 covariance_by_insertion(const PathPoint &pt) const;
    // Codes of the global terms available as one vector per station.
    std::vector<std::string> global_codes() const;
    void set_global_codes(const std::vector<std::string> &codes);

    // Upper bound of √trace(C) over the stations (from the totals; no per-term work).
    double sigma_bound() const;
    // Blocks of consecutive arcs for bounds: a ball holding the arcs, and an upper bound of
    // σ = √trace C over the block's points (kBoundFactor × its stations' maximum).
    struct Block {
        Vec3 c{};
        double r = 0, sigma = 0;
        std::size_t first = 0, last = 0; // arcs [first, last)
    };
    std::size_t blocks() const { return blk_r_.size(); }
    Block block(std::size_t b) const;
    // True when some point of arc k is closer to p than `dist` (exact).
    bool arc_within(std::size_t k, const Vec3 &p, double dist) const;
    // Lower bound of the distance from any point of the ball (c, r) to the path.
    double distance_lower_bound(const Vec3 &c, double r) const;
    // Axis-aligned box that contains the whole path (stations and arcs).
    const std::array<Vec3, 2> &box() const { return box_; }

    struct Closest {
        PathPoint pt;
        double distance = 0;
        bool found = false;
    };
    // Closest point to p (3-D) or, in a plane through p with unit normal g, the closest point
    // of the path that lies in that plane (found = false when the path does not cross it).
    // `hint` is a segment to try first (speeds up successive queries).
    Closest closest(const Vec3 &p, std::size_t hint) const;
    Closest closest_in_plane(const Vec3 &p, const Vec3 &g, std::size_t hint) const;

private:
    struct Detail;
    void ensure_detail() const;

    std::string name_;
    const ToolModel *model_;
    PreparedWell well_;
    TimeBase time_;
    Vec3 slot_{};
    double hole_radius_ = 0;
    std::vector<double> md_, inc_, azi_, n_, e_, v_;
    std::vector<Vec3> t_;                                       // unit tangents
    std::vector<double> mid_n_, mid_e_, mid_v_, rad_;           // segment balls
    std::vector<double> blk_n_, blk_e_, blk_v_, blk_r_, blk_s_; // blocks of segments
    std::array<Vec3, 2> box_{};
    CovarianceTable total_;
    double sigma_bound_ = 0;
    std::vector<std::string> g_codes_;
    mutable std::unique_ptr<Detail> detail_;
};

struct ClearanceRow {
    double ref_md = 0, ref_tvd = 0, ref_north = 0, ref_east = 0;
    double offset_md = 0, offset_tvd = 0, offset_north = 0, offset_east = 0;
    double bearing = 0;  // rad, [0, 2π), of the offset point seen from the reference point
    double distance = 0; // D, m
    double ref_pcr = 0, offset_pcr = 0, calc_hole = 0; // m; calc_hole = R_ref + R_off
    double sigma_s = 0;                                // m
    double sf = 0, masd = 0, separation = 0;
};

struct ClearancePair {
    std::vector<ClearanceRow> rows;
    bool pruned = false;        // not evaluated: SF ≥ sf_lower_bound ≥ options.sf_cutoff
    bool beyond_cutoff = false; // SF ≥ options.sf_cutoff everywhere (rows left out)
    double sf_lower_bound = 0;
    std::size_t no_point = 0; // reference points with no offset point (plane scans)
    std::size_t min_row = 0;  // row of the minimum SF (when rows is not empty)
};

// Reference points: the stations, plus points every `step` m of MD when step > 0.
std::vector<PathPoint> reference_points(const ClearanceWell &ref, double step);

// Lower bound of SF over every pair of points of the two wells (boxes and σ bounds).
double sf_lower_bound(const ClearanceWell &ref, const ClearanceWell &off,
                      const ClearanceOptions &o);

// One offset evaluated one reference point at a time: the body of evaluate_pair, for a caller
// whose reference points arrive one by one (`eou run --follow --offset`, docs/clearance.md §9).
// `ref_codes` are the reference's global codes (used when o.correlated), `ref_radius` is R_ref
// (m). Each call searches from the segment of the previous closest point, then prunes the rest
// of the offset by its bounding balls (ClearanceWell::closest). Not thread-safe for one object.
class OffsetScan {
public:
    OffsetScan(const ClearanceWell &off, const std::vector<std::string> &ref_codes,
               double ref_radius, const ClearanceOptions &o);
    // The row of reference point `p` with 1σ NEV covariance `ref_cov` (m²) and, when
    // o.correlated, the reference's G vectors `ref_g` in `ref_codes` order (else may be null).
    // False when the scan plane of p holds no offset point (row unchanged).
    bool evaluate(const PathPoint &p, const Cov6 &ref_cov, const std::vector<Vec3> *ref_g,
                  ClearanceRow &row);
    const ClearanceWell &offset() const { return *off_; }

private:
    const ClearanceWell *off_;
    ClearanceOptions o_;
    double ref_radius_ = 0;
    std::vector<std::pair<std::size_t, std::size_t>> shared_; // (reference, offset) G indices
    std::vector<Vec3> og_;
    std::size_t hint_ = 0;
};

// Evaluates one offset against the reference at `points` (from reference_points). `ref_cov`
// and `ref_g` are the reference covariances and G vectors at those points (precomputed once).
ClearancePair evaluate_pair(const ClearanceWell &ref, const std::vector<PathPoint> &points,
                            const std::vector<Cov6> &ref_cov,
                            const std::vector<std::vector<Vec3>> &ref_g, const ClearanceWell &off,
                            const ClearanceOptions &o);

// Rows at stations: each station p >= first_a of A (the reference) against the station
// q >= first_b of B nearest to it in 3-D (a walk from the previous row's q to the nearest
// local minimum: O(stations)). Positions are the rows' plus `slot`; PCRs from the rows'
// covariances; σ_S² = sigma2(p, q, u), or PCR_A² + PCR_B² when sigma2 is empty.
using StationSigma = std::function<double(std::size_t p, std::size_t q, const Vec3 &u)>;
std::vector<ClearanceRow> station_pair_rows(const std::vector<StationRow> &ra, std::size_t first_a,
                                            const std::vector<StationRow> &rb, std::size_t first_b,
                                            const Vec3 &slot, double radius_a, double radius_b,
                                            const StationSigma &sigma2, const ClearanceOptions &o);

// A well and its sidetrack, sharing stations 0..m (SharedWellPair, docs/clearance.md §2.3):
// one row per station p of well A (the reference) at or below m, against the station q of B
// at or below m nearest to it (a local search from the previous row's q, so O(stations));
// stations only, because the pair's relative covariance is known at station pairs. `shared`:
// σ_S² = uᵀ C_rel(p, q) u (the shared sources removed); otherwise PCR_A² + PCR_B² (the wells
// as independent). Both wells start at `slot`; R_A, R_B hole radii in m. At the kick-off
// station itself D = 0 and, shared, σ_S = 0: SF = −(R_A + R_B + S_m)/(k σ_pa), finite.
std::vector<ClearanceRow> shared_pair_rows(const SharedWellPair &pair, const Vec3 &slot,
                                           double radius_a, double radius_b, bool shared,
                                           const ClearanceOptions &o);

// How σ_S combines the two wells of a parent/sidetrack pair (docs/clearance.md §2.3):
// DeepestCommonPoint (default) -- both wells' covariances zeroed at the kick-off and propagated
// from there; Independent -- PCR_A² + PCR_B² of the full wells; Shared -- uᵀ C_rel u with the
// shared sources removed (SharedWellPair).
enum class PairSigma { DeepestCommonPoint, Independent, Shared };

// The rows of a parent (tools, survey) against its sidetrack `side` (make_sidetrack), both at
// `slot`, hole radii R_A, R_B, with σ_S per `mode`; also the two wells' station rows (site
// frame minus slot) from the first row on, for plots. One code path for every caller (the CLI,
// the report, the Python module). InputError at `kop_where` when the kick-off is above the
// parent's first station below its tie-on (SharedWellPair's modes need one shared station).
struct SidetrackPairRows {
    std::vector<ClearanceRow> rows;
    std::size_t min_row = 0;
    // Deepest common point with one tool per well below the KOP: the offset point interpolated
    // between stations (as for any offset); otherwise rows at stations only.
    bool interpolated = false;
    std::vector<StationRow> path_a, path_b;
    std::vector<std::string> warnings;
};
SidetrackPairRows sidetrack_pair_rows(const WellTools &parent_tools, const Survey &parent,
                                      const SidetrackWell &side, const RunSettings &settings,
                                      const Vec3 &slot, double radius_a, double radius_b,
                                      PairSigma mode, const SourceLocation &kop_where,
                                      const ClearanceOptions &o);

// SF, MASD and separation from D, σ_S and the constants (finite for D = 0).
void separation_rule(ClearanceRow &row, const ClearanceOptions &o);

} // namespace eou
