// Sidetracks: see sidetrack.hpp. docs/survey-program.md §5; docs/error-model.md §1.3 (the
// minimum-curvature interpolation of the direction at the KOP).
#include "eou/sidetrack.hpp"

#include "eou/error.hpp"
#include "eou/io/table.hpp"

#include <cmath>

namespace eou {

namespace {

std::string md_text(double m) { return io::number_text(m, 10) + " m"; }

// Direction at fraction f of the arc between (i1, a1) and (i2, a2): the slerp of the unit
// tangents, which is what minimum curvature assumes along the course.
void interpolate(double i1, double a1, double i2, double a2, double f, double& inc, double& azi) {
    const double t1[3] = {std::sin(i1) * std::cos(a1), std::sin(i1) * std::sin(a1), std::cos(i1)};
    const double t2[3] = {std::sin(i2) * std::cos(a2), std::sin(i2) * std::sin(a2), std::cos(i2)};
    const double beta = dogleg(i1, a1, i2, a2);
    double w1 = 1 - f, w2 = f;
    if (beta > 1e-9) {
        w1 = std::sin((1 - f) * beta) / std::sin(beta);
        w2 = std::sin(f * beta) / std::sin(beta);
    }
    double t[3];
    for (int c = 0; c < 3; ++c) t[c] = w1 * t1[c] + w2 * t2[c];
    const double h = std::hypot(t[0], t[1]);
    inc = std::atan2(h, t[2]);
    azi = h > 0 ? wrap_two_pi(std::atan2(t[1], t[0])) : a1;
}

} // namespace

SidetrackWell make_sidetrack(const Survey& parent, const WellTools& parent_tools, double kop,
                             const Survey& own, const WellTools& own_tools,
                             const SourceLocation& kop_where) {
    if (parent.size() < 2)
        throw InputError({parent.source, 0, 0, ""}, "the parent survey has no station after its tie-on");
    if (!(kop > parent.md.front() && kop <= parent.md.back()))
        throw InputError(kop_where, "kop_md = " + md_text(kop) + " is outside the parent " +
                                        parent.source + " (stations from MD " +
                                        md_text(parent.md.front()) + " to " +
                                        md_text(parent.md.back()) +
                                        "); expected a KOP below the parent's tie-on and at or "
                                        "above its last station");
    if (own.azimuth_reference != parent.azimuth_reference)
        throw InputError({own.source, 0, 0, "azimuth_reference"},
                         "the sidetrack survey's azimuths are not in the parent's reference; "
                         "expected both surveys in the same azimuth reference (true, grid or magnetic)");
    SidetrackWell w;
    Survey& s = w.survey;
    s.source = own.source;
    s.azimuth_reference = own.azimuth_reference;
    s.params = own.params;
    s.params.fill_from(parent.params);
    s.metadata = own.metadata;
    const bool time = !parent.time_s.empty() && !own.time_s.empty();
    auto add = [&](double md, double inc, double azi, double t, int line) {
        s.md.push_back(md);
        s.inc.push_back(inc);
        s.azi.push_back(azi);
        if (time) s.time_s.push_back(t);
        s.line.push_back(line);
    };
    std::size_t j = 0;
    for (; j < parent.size() && parent.md[j] < kop; ++j)
        add(parent.md[j], parent.inc[j], parent.azi[j], time ? parent.time_s[j] : 0.0, 0);
    if (parent.md[j] == kop) {
        add(kop, parent.inc[j], parent.azi[j], time ? parent.time_s[j] : 0.0, 0);
    } else {
        const double f = (kop - parent.md[j - 1]) / (parent.md[j] - parent.md[j - 1]);
        double inc = 0, azi = 0;
        interpolate(parent.inc[j - 1], parent.azi[j - 1], parent.inc[j], parent.azi[j], f, inc, azi);
        add(kop, inc, azi,
            time ? parent.time_s[j - 1] + f * (parent.time_s[j] - parent.time_s[j - 1]) : 0.0, 0);
        w.kop_interpolated = true;
    }
    w.kop_index = s.size() - 1;
    for (std::size_t k = 0; k < own.size(); ++k) {
        if (own.md[k] <= kop) {
            ++w.own_dropped;
            continue;
        }
        add(own.md[k], own.inc[k], own.azi[k], time ? own.time_s[k] : 0.0, own.line_of(k));
    }
    if (s.size() == w.kop_index + 1)
        throw InputError({own.source, 0, 0, "md"},
                         "the sidetrack survey has no station below the KOP (MD " + md_text(kop) +
                             "); expected the sidetrack's own stations below its kick-off");

    w.tools = own_tools;
    w.tools.legs.clear();
    w.tools.tie_on = parent_tools.tie_on;
    if (!parent.tvd.empty()) w.tools.tie_on.tvd = parent.tvd.front();
    w.tools.well.fill_from(parent_tools.well);
    for (const ToolLeg& l : parent_tools.legs) {
        ToolLeg cut = l;
        if (cut.to_md >= kop) {
            cut.to_md = kop;
            w.tools.legs.push_back(cut);
            break;
        }
        w.tools.legs.push_back(cut);
    }
    for (const ToolLeg& l : own_tools.legs) {
        if (!(l.to_md > kop))
            throw InputError(l.where, "this leg ends at MD " + md_text(l.to_md) +
                                          ", at or above the KOP (" + md_text(kop) +
                                          "); expected the sidetrack's legs below its kick-off "
                                          "(above it, the parent's legs measured the well)");
        w.tools.legs.push_back(l);
    }
    w.tools.program = true;
    return w;
}

} // namespace eou
