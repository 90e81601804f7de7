// Sidetracks (docs/survey-program.md §5): a well that follows its parent to the kick-off MD
// (KOP), then its own survey. Above the KOP its stations are the parent's, measured by the
// parent's legs; below it, its own legs. The result is one well that the façade (run.hpp) runs
// like any program, so every parent error source up to the KOP is in the sidetrack's covariance.
#pragma once

#include "eou/run.hpp"
#include "eou/survey.hpp"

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

} // namespace eou
