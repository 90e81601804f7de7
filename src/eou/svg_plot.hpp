// A small SVG x-y plot writer: linear or log10 axes with real ticks (1-2-5 steps on linear axes,
// decades with 2..9 minor ticks on log axes), tick labels, axis labels, a legend, lines,
// markers and vertical error bars. No dependencies; deterministic output (fixed number format).
#pragma once

#include <cstddef>
#include <iosfwd>
#include <optional>
#include <string>
#include <vector>

namespace eou::svg {

struct Series {
    std::string label; // legend text (empty: not in the legend)
    std::vector<double> x, y;
    std::vector<double> y_lo, y_hi; // optional error bars (same size as y, or empty)
    std::string color = "#1f77b4";
    bool line = true;
    bool markers = false;
    bool dashed = false;
};

// A shaded x range behind the data (e.g. the MD range of a survey-program leg), labelled at
// the top of the frame.
struct Band {
    double x0 = 0, x1 = 0;
    std::string label;
    std::string color = "#eeeeee";
};

struct Axis {
    std::string label;
    bool log = false;
    std::optional<double> min, max; // default: from the data (log axes: whole decades)
    bool reverse = false;           // values grow downwards (y) / leftwards (x), e.g. depth
};

struct Plot {
    std::string title;
    Axis x, y;
    std::vector<Series> series;
    std::vector<Band> bands; // drawn first, under the series
    int width = 760;
    int height = 520;
    bool equal_aspect = false; // linear axes: same metres per pixel on x and y (plan views)
    std::string clip_id = "frame"; // unique per plot when several SVGs share one HTML page
    bool xmlns = true;             // false: no namespace attribute (inline SVG in HTML5)
};

// Bounded drawing: a series of more than kMaxDrawnPoints points is drawn decimated. Its points,
// in order, are cut into kDecimationRuns runs of equal length, and each run keeps the points of
// smallest and largest x and of smallest and largest y (plus the series' first and last point):
// at most 4 * kDecimationRuns + 2 points, with every extreme and the envelope of the curve kept
// exactly (a 760-px figure cannot show more). Axis ranges still come from every point.
inline constexpr std::size_t kMaxDrawnPoints = 4000;
inline constexpr std::size_t kDecimationRuns = 1000;

// The indices of the points of `s` that are drawn, ascending.
std::vector<std::size_t> drawn_points(const Series &s);

// Points that cannot be drawn (non-finite, or <= 0 on a log axis) are skipped.
void write_svg(std::ostream &out, const Plot &plot);

} // namespace eou::svg
