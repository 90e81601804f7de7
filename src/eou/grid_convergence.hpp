// Grid convergence of a projected coordinate system (docs/raw-survey.md §6): the angle γ from
// true north to grid north at a point, positive when grid north is east of true north (east of
// the central meridian in the northern hemisphere), so that AzT = AzG + γ. Computed by PROJ
// (proj_factors, the meridian convergence of the CRS's projection at the point).
#pragma once

#include <string>

namespace eou {

// `crs`: "EPSG:NNNN" (a projected CRS) or a UTM zone "31N" / "UTM31S" (WGS 84 / UTM,
// EPSG:326zz / 327zz). Latitude and longitude in rad (WGS 84 geodetic). Returns γ in rad.
// InputError (field "crs") when the CRS is unknown, not projected, or the point is outside
// what its projection can compute.
double grid_convergence(const std::string& crs, double latitude, double longitude);

// The EPSG code a `crs` text stands for ("31N" -> "EPSG:32631"); other text is returned as is.
std::string crs_code(const std::string& crs);

} // namespace eou
