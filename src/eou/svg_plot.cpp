// SVG plot writer (see svg_plot.hpp).
#include "eou/svg_plot.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <limits>
#include <ostream>

namespace eou::svg {

namespace {

std::string num(double v, int digits = 6) {
    if (v == 0)
        return "0";
    char buf[64];
    auto r = std::to_chars(buf, buf + sizeof buf, v, std::chars_format::general, digits);
    return std::string(buf, r.ptr);
}

std::string esc(const std::string &s) {
    std::string o;
    for (char c : s) {
        if (c == '<')
            o += "&lt;";
        else if (c == '>')
            o += "&gt;";
        else if (c == '&')
            o += "&amp;";
        else if (c == '"')
            o += "&quot;";
        else
            o += c;
    }
    return o;
}

struct Scale {
    bool log = false;
    double lo = 0, hi = 1; // in data units
    double p0 = 0, p1 = 1; // pixel positions of lo, hi
    double operator()(double v) const {
        const double a = log ? std::log10(v) : v;
        const double l = log ? std::log10(lo) : lo;
        const double h = log ? std::log10(hi) : hi;
        return p0 + (a - l) / (h - l) * (p1 - p0);
    }
};

bool drawable(double v, bool log) {
    return std::isfinite(v) && (!log || v > 0);
}

void range_of(const Plot &p, bool x_axis, double &lo, double &hi) {
    const Axis &ax = x_axis ? p.x : p.y;
    lo = std::numeric_limits<double>::infinity();
    hi = -lo;
    for (const Series &s : p.series) {
        const auto &v = x_axis ? s.x : s.y;
        for (std::size_t i = 0; i < v.size(); ++i) {
            if (!drawable(v[i], ax.log))
                continue;
            lo = std::min(lo, v[i]);
            hi = std::max(hi, v[i]);
            if (!x_axis && i < s.y_lo.size() && drawable(s.y_lo[i], ax.log))
                lo = std::min(lo, s.y_lo[i]);
            if (!x_axis && i < s.y_hi.size() && drawable(s.y_hi[i], ax.log))
                hi = std::max(hi, s.y_hi[i]);
        }
    }
    if (!std::isfinite(lo)) {
        lo = ax.log ? 1 : 0;
        hi = ax.log ? 10 : 1;
    }
    if (ax.log) {
        lo = std::pow(10.0, std::floor(std::log10(lo) + 1e-9));
        hi = std::pow(10.0, std::ceil(std::log10(hi) - 1e-9));
        if (hi <= lo)
            hi = lo * 10;
    } else {
        if (hi <= lo) {
            hi = lo + 1;
            lo -= 1;
        }
        const double pad = 0.05 * (hi - lo);
        lo -= pad;
        hi += pad;
    }
    if (ax.min)
        lo = *ax.min;
    if (ax.max)
        hi = *ax.max;
}

struct Tick {
    double v;
    bool major;
};

std::vector<Tick> ticks(const Scale &s) {
    std::vector<Tick> t;
    if (s.log) {
        const int d0 = static_cast<int>(std::floor(std::log10(s.lo) + 1e-9));
        const int d1 = static_cast<int>(std::ceil(std::log10(s.hi) - 1e-9));
        const int step = std::max(1, (d1 - d0 + 9) / 10); // at most ~10 labelled decades
        for (int d = d0; d <= d1; ++d) {
            const double base = std::pow(10.0, d);
            if (base >= s.lo * (1 - 1e-9) && base <= s.hi * (1 + 1e-9))
                t.push_back({base, (d - d0) % step == 0});
            if (step == 1)
                for (int k = 2; k <= 9; ++k) {
                    const double v = k * base;
                    if (v > s.lo && v < s.hi)
                        t.push_back({v, false});
                }
        }
        return t;
    }
    const double span = s.hi - s.lo;
    const double raw = span / 6;
    const double mag = std::pow(10.0, std::floor(std::log10(raw)));
    double step = mag;
    for (double f : {1.0, 2.0, 5.0, 10.0})
        if (f * mag >= raw) {
            step = f * mag;
            break;
        }
    for (double v = std::ceil(s.lo / step) * step; v <= s.hi + 1e-9 * step; v += step)
        t.push_back({std::abs(v) < 1e-12 * step ? 0.0 : v, true});
    return t;
}

std::string tick_label(double v, bool log) {
    if (log) {
        const int d = static_cast<int>(std::lround(std::log10(v)));
        if (d >= -2 && d <= 3)
            return num(std::pow(10.0, d));
        return "1e" + std::to_string(d);
    }
    return num(v, 4);
}

} // namespace

std::vector<std::size_t> drawn_points(const Series &s) {
    const std::size_t n = std::min(s.x.size(), s.y.size());
    std::vector<std::size_t> out;
    if (n <= kMaxDrawnPoints || s.decimated) {
        out.resize(n);
        for (std::size_t i = 0; i < n; ++i) out[i] = i;
        return out;
    }
    out.push_back(0);
    for (std::size_t b = 0; b < kDecimationRuns; ++b) {
        const std::size_t lo = n * b / kDecimationRuns, hi = n * (b + 1) / kDecimationRuns;
        std::size_t ext[4] = {lo, lo, lo, lo}; // min x, max x, min y, max y
        for (std::size_t i = lo; i < hi; ++i) {
            if (s.x[i] < s.x[ext[0]]) ext[0] = i;
            if (s.x[i] > s.x[ext[1]]) ext[1] = i;
            if (s.y[i] < s.y[ext[2]]) ext[2] = i;
            if (s.y[i] > s.y[ext[3]]) ext[3] = i;
        }
        std::sort(ext, ext + 4);
        for (std::size_t i : ext)
            if (i > out.back()) out.push_back(i);
    }
    if (out.back() != n - 1) out.push_back(n - 1);
    return out;
}

Decimator::Decimator(std::size_t n) : n_(n) {
    const std::size_t keep = n <= kMaxDrawnPoints ? n : 4 * kDecimationRuns + 2;
    x_.reserve(keep);
    y_.reserve(keep);
    run_end_ = n / kDecimationRuns; // end of run 0 (decimated series only)
}

void Decimator::keep(const Point &p) {
    x_.push_back(p.x);
    y_.push_back(p.y);
    kept_last_ = p.i;
    any_ = true;
}

void Decimator::add(double x, double y) {
    const Point p{next_++, x, y};
    last_ = p;
    if (n_ <= kMaxDrawnPoints) {
        keep(p);
        return;
    }
    if (p.i == 0) keep(p);
    // The runs of drawn_points(): [n*b/R, n*(b+1)/R).
    const std::size_t lo = n_ * run_ / kDecimationRuns;
    if (p.i == lo) {
        for (Point &e : ext_) e = p;
    } else {
        if (p.x < ext_[0].x) ext_[0] = p;
        if (p.x > ext_[1].x) ext_[1] = p;
        if (p.y < ext_[2].y) ext_[2] = p;
        if (p.y > ext_[3].y) ext_[3] = p;
    }
    if (p.i + 1 == run_end_) {
        Point e[4] = {ext_[0], ext_[1], ext_[2], ext_[3]};
        std::sort(e, e + 4, [](const Point &a, const Point &b) { return a.i < b.i; });
        for (const Point &q : e)
            if (q.i > kept_last_) keep(q);
        ++run_;
        run_end_ = n_ * (run_ + 1) / kDecimationRuns;
    }
}

void Decimator::take(Series &s) {
    if (n_ > kMaxDrawnPoints && any_ && kept_last_ != n_ - 1) keep(last_);
    s.x = std::move(x_);
    s.y = std::move(y_);
    s.decimated = true;
    x_.clear();
    y_.clear();
}

void write_svg(std::ostream &out, const Plot &p) {
    const double W = p.width, H = p.height;
    const double left = 90, right = 30, top = p.title.empty() ? 20 : 45, bottom = 60;
    Scale sx, sy;
    sx.log = p.x.log;
    sy.log = p.y.log;
    range_of(p, true, sx.lo, sx.hi);
    range_of(p, false, sy.lo, sy.hi);
    sx.p0 = left;
    sx.p1 = W - right;
    sy.p0 = H - bottom;
    sy.p1 = top;
    if (p.equal_aspect && !sx.log && !sy.log) {
        // Widen the range of the axis with fewer data units per pixel.
        const double ux = (sx.hi - sx.lo) / (sx.p1 - sx.p0), uy = (sy.hi - sy.lo) / (sy.p0 - sy.p1);
        if (ux > uy) {
            const double c = 0.5 * (sy.lo + sy.hi), h = 0.5 * ux * (sy.p0 - sy.p1);
            sy.lo = c - h;
            sy.hi = c + h;
        } else if (uy > ux) {
            const double c = 0.5 * (sx.lo + sx.hi), h = 0.5 * uy * (sx.p1 - sx.p0);
            sx.lo = c - h;
            sx.hi = c + h;
        }
    }
    // Frame edges, before a reversed axis swaps its pixel ends.
    const double fx0 = sx.p0, fx1 = sx.p1, fy0 = sy.p0, fy1 = sy.p1;
    if (p.x.reverse)
        std::swap(sx.p0, sx.p1);
    if (p.y.reverse)
        std::swap(sy.p0, sy.p1);

    out << "<svg" << (p.xmlns ? " xmlns=\"http://www.w3.org/2000/svg\"" : "") << " width=\"" << W << "\" height=\"" << H
        << "\" viewBox=\"0 0 " << W << ' ' << H
        << "\" font-family=\"sans-serif\" font-size=\"12\">\n";
    out << "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n";
    if (!p.title.empty())
        out << "<text x=\"" << W / 2 << "\" y=\"25\" text-anchor=\"middle\" font-size=\"15\">"
            << esc(p.title) << "</text>\n";
    // Grid and ticks.
    out << "<g stroke=\"#ddd\" stroke-width=\"1\">\n";
    for (const Tick &t : ticks(sx))
        out << "<line x1=\"" << num(sx(t.v)) << "\" y1=\"" << fy1 << "\" x2=\"" << num(sx(t.v))
            << "\" y2=\"" << fy0 << "\"" << (t.major ? "" : " stroke-opacity=\"0.5\"") << "/>\n";
    for (const Tick &t : ticks(sy))
        out << "<line x1=\"" << fx0 << "\" y1=\"" << num(sy(t.v)) << "\" x2=\"" << fx1
            << "\" y2=\"" << num(sy(t.v)) << "\"" << (t.major ? "" : " stroke-opacity=\"0.5\"")
            << "/>\n";
    out << "</g>\n";
    out << "<rect x=\"" << fx0 << "\" y=\"" << fy1 << "\" width=\"" << fx1 - fx0
        << "\" height=\"" << fy0 - fy1 << "\" fill=\"none\" stroke=\"black\"/>\n";
    out << "<g stroke=\"black\">\n";
    for (const Tick &t : ticks(sx)) {
        const double len = t.major ? 6 : 3;
        out << "<line x1=\"" << num(sx(t.v)) << "\" y1=\"" << fy0 << "\" x2=\"" << num(sx(t.v))
            << "\" y2=\"" << fy0 - len << "\"/>\n";
    }
    for (const Tick &t : ticks(sy)) {
        const double len = t.major ? 6 : 3;
        out << "<line x1=\"" << fx0 << "\" y1=\"" << num(sy(t.v)) << "\" x2=\"" << fx0 + len
            << "\" y2=\"" << num(sy(t.v)) << "\"/>\n";
    }
    out << "</g>\n";
    for (const Tick &t : ticks(sx))
        if (t.major)
            out << "<text x=\"" << num(sx(t.v)) << "\" y=\"" << fy0 + 18
                << "\" text-anchor=\"middle\">" << esc(tick_label(t.v, sx.log)) << "</text>\n";
    for (const Tick &t : ticks(sy))
        if (t.major)
            out << "<text x=\"" << fx0 - 8 << "\" y=\"" << num(sy(t.v) + 4)
                << "\" text-anchor=\"end\">" << esc(tick_label(t.v, sy.log)) << "</text>\n";
    out << "<text x=\"" << (fx0 + fx1) / 2 << "\" y=\"" << H - 18
        << "\" text-anchor=\"middle\">" << esc(p.x.label) << "</text>\n";
    out << "<text x=\"20\" y=\"" << (fy0 + fy1) / 2
        << "\" text-anchor=\"middle\" transform=\"rotate(-90 20 " << (fy0 + fy1) / 2 << ")\">"
        << esc(p.y.label) << "</text>\n";

    // Data, clipped to the frame.
    out << "<defs><clipPath id=\"" << esc(p.clip_id) << "\"><rect x=\"" << fx0 << "\" y=\"" << fy1 << "\" width=\""
        << fx1 - fx0 << "\" height=\"" << fy0 - fy1 << "\"/></clipPath></defs>\n";
    out << "<g clip-path=\"url(#" << esc(p.clip_id) << ")\">\n";
    for (const Band &b : p.bands) {
        if (!std::isfinite(b.x0) || !std::isfinite(b.x1) || !drawable(b.x0, sx.log) ||
            !drawable(b.x1, sx.log))
            continue;
        const double a = std::min(sx(b.x0), sx(b.x1)), c = std::max(sx(b.x0), sx(b.x1));
        out << "<rect x=\"" << num(a) << "\" y=\"" << fy1 << "\" width=\"" << num(c - a)
            << "\" height=\"" << fy0 - fy1 << "\" fill=\"" << esc(b.color) << "\"/>\n";
        if (!b.label.empty())
            out << "<text x=\"" << num(a + 3) << "\" y=\"" << fy1 + 12
                << "\" font-size=\"10\" fill=\"#555555\">" << esc(b.label) << "</text>\n";
    }
    for (const Series &s : p.series) {
        const std::string col = esc(s.color);
        const std::vector<std::size_t> shown = drawn_points(s);
        for (std::size_t i : shown) {
            if (i >= s.y_lo.size() || i >= s.y_hi.size()) break;
            if (!drawable(s.x[i], sx.log) || !drawable(s.y_lo[i], sy.log) ||
                !drawable(s.y_hi[i], sy.log))
                continue;
            out << "<line x1=\"" << num(sx(s.x[i])) << "\" y1=\"" << num(sy(s.y_lo[i]))
                << "\" x2=\"" << num(sx(s.x[i])) << "\" y2=\"" << num(sy(s.y_hi[i]))
                << "\" stroke=\"" << col << "\" stroke-opacity=\"0.6\"/>\n";
        }
        if (s.line) {
            out << "<polyline fill=\"none\" stroke=\"" << col << "\" stroke-width=\"1.8\""
                << (s.dashed ? " stroke-dasharray=\"6 4\"" : "") << " points=\"";
            for (std::size_t i : shown)
                if (drawable(s.x[i], sx.log) && drawable(s.y[i], sy.log))
                    out << num(sx(s.x[i])) << ',' << num(sy(s.y[i])) << ' ';
            out << "\"/>\n";
        }
        if (s.markers)
            for (std::size_t i : shown)
                if (drawable(s.x[i], sx.log) && drawable(s.y[i], sy.log))
                    out << "<circle cx=\"" << num(sx(s.x[i])) << "\" cy=\"" << num(sy(s.y[i]))
                        << "\" r=\"2.5\" fill=\"" << col << "\"/>\n";
    }
    out << "</g>\n";
    // Legend (top right).
    // Legend box sized to the longest label (~6.6 px per character at 12 px), white backing so
    // that it stays readable over the data.
    std::size_t longest = 0, entries = 0;
    for (const Series &s : p.series) {
        if (s.label.empty())
            continue;
        std::size_t chars = 0;
        for (unsigned char c : s.label)
            chars += (c & 0xC0) != 0x80;
        longest = std::max(longest, chars);
        ++entries;
    }
    // Entries that do not fit one column of the frame's height go into more columns (right to
    // left); past the frame's width the rest is summarised in a last "… and N more" entry, so
    // the legend never leaves the frame (20+ holes or pairs).
    const std::size_t per_col =
        std::max<std::size_t>(1, static_cast<std::size_t>((fy0 - fy1 - 16) / 16));
    if (entries > per_col) // several columns, perhaps a closing "… and N more"
        longest = std::max(longest, 11 + std::to_string(entries).size());
    const double entry_w = 42 + 6.6 * static_cast<double>(longest);
    const std::size_t max_cols =
        std::max<std::size_t>(1, static_cast<std::size_t>((fx1 - fx0 - 16) / entry_w));
    const std::size_t cols = std::min(max_cols, (entries + per_col - 1) / std::max<std::size_t>(per_col, 1));
    const std::size_t capacity = std::max<std::size_t>(cols, 1) * per_col;
    const std::size_t shown = entries > capacity ? capacity - 1 : entries;
    const std::size_t used_cols = std::max<std::size_t>(1, cols);
    const std::size_t rows = std::min(per_col, entries > capacity ? per_col : (entries + used_cols - 1) / used_cols);
    const std::size_t rows_used = used_cols == 1 ? std::min(per_col, entries) : rows;
    const double lx0 = std::max(fx0 + 8, fx1 - 12 - (36 + 6.6 * static_cast<double>(longest)) -
                                             entry_w * static_cast<double>(used_cols - 1));
    if (entries > 0)
        out << "<rect x=\"" << num(lx0 - 6) << "\" y=\"" << num(fy1 + 4) << "\" width=\""
            << num(std::min(fx1 - lx0, entry_w * static_cast<double>(used_cols))) << "\" height=\""
            << num(16.0 * static_cast<double>(entries > capacity ? per_col : rows_used) + 6)
            << "\" fill=\"white\" fill-opacity=\"0.85\" stroke=\"#999\"/>\n";
    std::size_t k = 0;
    const std::size_t col_rows = entries > capacity ? per_col : rows_used;
    for (const Series &s : p.series) {
        if (s.label.empty())
            continue;
        if (k >= shown)
            break;
        const double lx = lx0 + entry_w * static_cast<double>(k / col_rows);
        const double ly = fy1 + 16 + 16.0 * static_cast<double>(k % col_rows);
        out << "<line x1=\"" << lx << "\" y1=\"" << ly - 4 << "\" x2=\"" << lx + 24 << "\" y2=\""
            << ly - 4 << "\" stroke=\"" << esc(s.color) << "\" stroke-width=\"2\""
            << (s.dashed ? " stroke-dasharray=\"6 4\"" : "") << "/>\n";
        out << "<text x=\"" << lx + 30 << "\" y=\"" << ly << "\">" << esc(s.label) << "</text>\n";
        ++k;
    }
    if (shown < entries) {
        const double lx = lx0 + entry_w * static_cast<double>(shown / col_rows);
        const double ly = fy1 + 16 + 16.0 * static_cast<double>(shown % col_rows);
        out << "<text x=\"" << lx + 30 << "\" y=\"" << ly << "\">\u2026 and "
            << entries - shown << " more</text>\n";
    }
    out << "</svg>\n";
}

} // namespace eou::svg
