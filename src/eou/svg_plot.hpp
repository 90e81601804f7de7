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
    // x and y are already the points to draw (made by a Decimator): drawn all, not decimated
    // again.
    bool decimated = false;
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

// drawn_points() computed as the points arrive, for a series of `n` points (known in advance)
// that is never held whole: add() every point in order, then take() gives a series of the
// drawn points only, marked `decimated` so that write_svg draws them all. Axis ranges are the
// same as from every point: each run keeps its extremes, so the series' extremes are kept.
class Decimator {
public:
    explicit Decimator(std::size_t n);
    void add(double x, double y);
    // The drawn points into s.x and s.y (s.decimated set); add() must have been called n times.
    void take(Series &s);

private:
    struct Point {
        std::size_t i;
        double x, y;
    };
    void keep(const Point &p);
    std::size_t n_, next_ = 0, run_ = 0, run_end_ = 0;
    Point ext_[4]{};          // min x, max x, min y, max y of the current run
    Point last_{};
    std::vector<double> x_, y_;
    std::size_t kept_last_ = 0; // index of the last point kept
    bool any_ = false;
};

// Points that cannot be drawn (non-finite, or <= 0 on a log axis) are skipped.
void write_svg(std::ostream &out, const Plot &plot);

} // namespace eou::svg
