// What every output reports at a station (docs/error-model.md §5): the 1σ NEV covariance and the
// K-scaled quantities derived from it -- per-axis sigmas, the horizontal error ellipse and the
// principal axes of the 3-D ellipsoid with each axis' direction.
//
// Notation -> identifiers: K -> k; σ_N = sqrt(C_NN) -> sigma_n (reported K·σ_N); horizontal
// semi-axes sqrt(λ) of the N-E block (§5.4) -> horizontal.major/minor; ellipsoid semi-axes
// sqrt(λ1) >= sqrt(λ2) >= sqrt(λ3) (§5.3) -> ellipsoid.axis[0..2]; axis directions as azimuth
// (clockwise from north, [0, 2π)) and inclination (from vertical down, [0, π/2]).
// Units: m, m² (1σ covariance), rad. Only lengths are scaled by K; angles and cov are not.
#pragma once

#include "eou/ellipsoid.hpp"
#include "eou/propagate.hpp"

#include <cstddef>
#include <cstdint>

namespace eou {

struct StationUncertainty {
    double sigma_n = 0, sigma_e = 0, sigma_v = 0; // m, K·sqrt(max(C_ii, 0))
    HorizontalEllipse horizontal;                 // semi-axes K-scaled, m; major_azi rad
    Ellipsoid ellipsoid;                          // axis[] K-scaled, m; azimuth/inclination rad
};

// The one derivation of K-sigma quantities from a 1σ covariance (every command uses it).
// `with_ellipsoid` false leaves `ellipsoid` zero: its eigen-decomposition is most of the cost,
// and callers that judge tolerances or draw ellipses do not need it.
StationUncertainty derive(const Cov6& c, double k, bool with_ellipsoid = true);

// One station of a well run: the survey station, its position, covariance and derived values.
struct StationRow {
    std::size_t index = 0;                          // station number, 0 = tie-on
    std::size_t leg = 0;                            // survey-program leg (0 for one model)
    int line = 0;                                   // source line (0 when unknown)
    double md = 0, inc = 0, azi = 0;                // m, rad (azimuth as surveyed)
    double north = 0, east = 0, tvd = 0;            // m, relative to the tie-on (tvd absolute)
    Cov6 cov;                                       // 1σ, m²
    StationUncertainty k_sigma;                     // derive(cov, K)
    // Validity rules of its leg's model the station breaks (ValidityBit of validity.hpp:
    // inc-range, xy-gyrocompass, gyro-continuous); 0 inside the model's validity.
    std::uint8_t validity = 0;
};

} // namespace eou
