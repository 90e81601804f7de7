// Grid convergence by PROJ: see grid_convergence.hpp.
#include "eou/grid_convergence.hpp"

#include "eou/error.hpp"

#include <proj.h>

#include <cctype>
#include <cmath>
#include <memory>

namespace eou {

std::string crs_code(const std::string& crs) {
    std::string t;
    for (char c : crs)
        if (!std::isspace(static_cast<unsigned char>(c))) t += static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
    if (t.rfind("UTM", 0) == 0) t = t.substr(3);
    if (t.size() >= 2 && t.size() <= 3 && (t.back() == 'N' || t.back() == 'S')) {
        const std::string digits = t.substr(0, t.size() - 1);
        bool ok = !digits.empty();
        for (char c : digits) ok = ok && std::isdigit(static_cast<unsigned char>(c));
        if (ok) {
            const int zone = std::stoi(digits);
            if (zone >= 1 && zone <= 60)
                return "EPSG:" + std::to_string((t.back() == 'N' ? 32600 : 32700) + zone);
        }
    }
    return crs;
}

double grid_convergence(const std::string& crs, double latitude, double longitude) {
    const std::string code = crs_code(crs);
    const SourceLocation where{"", 0, 0, "crs"};
    std::unique_ptr<PJ_CONTEXT, decltype(&proj_context_destroy)> ctx(proj_context_create(),
                                                                      proj_context_destroy);
    if (!ctx) throw InputError(where, "cannot start PROJ for the grid convergence");
    proj_log_level(ctx.get(), PJ_LOG_NONE);
    std::unique_ptr<PJ, decltype(&proj_destroy)> p(proj_create(ctx.get(), code.c_str()), proj_destroy);
    if (!p)
        throw InputError(where, "crs '" + crs + "' is not a coordinate reference system PROJ knows (" +
                                    proj_context_errno_string(ctx.get(), proj_context_errno(ctx.get())) +
                                    "); expected EPSG:NNNN of a projected CRS or a UTM zone such as 31N");
    if (proj_get_type(p.get()) != PJ_TYPE_PROJECTED_CRS)
        throw InputError(where, "crs '" + crs + "' is not a projected CRS, so it has no grid north; "
                                "expected a projected CRS (e.g. a UTM zone)");
    const PJ_COORD g = proj_coord(longitude, latitude, 0, 0);
    const PJ_FACTORS f = proj_factors(p.get(), g);
    if (proj_errno(p.get()) != 0 || !std::isfinite(f.meridian_convergence))
        throw InputError(where, "crs '" + crs + "': PROJ cannot compute the grid convergence at "
                                "this latitude and longitude (outside the projection's area?)");
    return f.meridian_convergence;
}

} // namespace eou
