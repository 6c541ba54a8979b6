#pragma once
// Finite-size-style scaling collapse across aspect ratios: find (a, b) such that the curves
// alpha^b y  vs  x alpha^a  of all alphas lie on one curve, with errors by a bootstrap over the
// points (host code; docs/analysis.md, "Scaling collapses").
//
// The collapse measure. Work in logarithms, X = ln x + a ln alpha and Y = ln y + b ln alpha.
// For every ordered pair of groups (j, k), j != k, and every point of j whose X lies inside the
// X range of k, the residual is Y_j - Y_k(X), with Y_k interpolated linearly (in X) between
// k's neighbouring points. The measure S(a, b) is the mean of the squared residuals over all
// such terms: 0 for a perfect collapse, the variance of the scatter about the master curve
// otherwise. Interpolation, not a fitted master curve, so no shape of F is assumed.
//
// Why b is solved, not searched: shifting b moves group j by b ln alpha_j, so each residual is
// r0 + b (ln alpha_j - ln alpha_k) with r0 its value at b = 0, and S is a quadratic in b for a
// fixed a (the overlap pattern depends on a alone). The best b is -sum(r0 D) / sum(D^2). Only a
// is searched: a grid over [a_min, a_max], then golden-section refinement around the best node.
//
// A collapse needs overlap: at a given a, at least `min_overlap_fraction` of the points must lie
// inside another group's range, every group must have at least `min_group_overlap` points
// inside another's (a group that only touches the others cannot be said to collapse with
// them), and at least 3 terms must exist; otherwise S is undefined there (pushing the curves
// apart cannot make a "perfect" collapse). An optimum on the edge of
// the search range is flagged (the range, not the data, decided it).

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <optional>
#include <random>
#include <sstream>
#include <string>
#include <vector>

namespace scpack::analysis
{

struct CollapsePoint
{
    double alpha = 0, x = 0, y = 0; // all > 0
};

struct CollapseOptions
{
    double a_min = -2, a_max = 8, a_step = 0.01; // the search range for a
    std::optional<double> fixed_a;               // set: a is not searched (only b is fitted)
    std::optional<double> fixed_b;               // set (with fixed_a): the measure at (a, b), nothing fitted
    double min_overlap_fraction = 0.25;          // of the points, inside another group's X range
    int min_group_overlap = 2;                   // of each group's points, inside another group's X range
    int bootstrap = 400;                         // resamples (0: no errors)
    std::uint64_t seed = 1;                      // of the bootstrap (deterministic)
};

struct CollapseFit
{
    bool ok = false;
    std::string reason; // why there is no collapse (when !ok)
    double a = 0, b = 0;
    double measure = 0;         // S(a, b), mean squared log residual
    long long terms = 0;        // residual terms at (a, b)
    int overlapping_points = 0; // points inside another group's range at a
    int points = 0, groups = 0;
    bool a_at_edge = false;                    // the optimum is on the edge of [a_min, a_max]
    std::optional<double> a_err, b_err;        // bootstrap: half the 16-84 % interval
    int bootstrap_ok = 0, bootstrap_total = 0; // resamples with a defined collapse
};

namespace detail
{

// One group: ln alpha and its points sorted by ln x.
struct CollapseGroup
{
    double ln_alpha = 0;
    std::vector<double> lx, ly;
};

inline std::vector<CollapseGroup> collapse_groups(std::vector<CollapsePoint> const& pts)
{
    std::vector<CollapsePoint> s = pts;
    std::sort(s.begin(), s.end(), [](auto const& p, auto const& q) { return p.alpha < q.alpha || (p.alpha == q.alpha && p.x < q.x); });
    std::vector<CollapseGroup> g;
    for (std::size_t i = 0; i < s.size(); ++i)
    {
        if (i == 0 || s[i].alpha != s[i - 1].alpha)
            g.push_back({std::log(s[i].alpha), {}, {}});
        g.back().lx.push_back(std::log(s[i].x));
        g.back().ly.push_back(std::log(s[i].y));
    }
    return g;
}

// Sums at one a: S(b) = (s0 + 2 b s1 + b^2 s2) / n; direct = sum of (r0 + b D)^2 at the b given
// (the quadratic form cancels to roundoff where S is tiny).
struct CollapseSums
{
    double s0 = 0, s1 = 0, s2 = 0, direct = 0;
    long long n = 0;
    int overlapping = 0;
    int least_group_overlap = 0; // the fewest overlapping points of any group
    std::size_t least_group = 0; // that group
};

inline CollapseSums collapse_sums(std::vector<CollapseGroup> const& g, double a, double b = 0)
{
    CollapseSums s;
    s.least_group_overlap = std::numeric_limits<int>::max();
    for (std::size_t j = 0; j < g.size(); ++j)
    {
        int const before = s.overlapping;
        for (std::size_t i = 0; i < g[j].lx.size(); ++i)
        {
            bool overlaps = false;
            for (std::size_t k = 0; k < g.size(); ++k)
            {
                if (k == j || g[k].lx.size() < 2)
                    continue;
                double const D = g[j].ln_alpha - g[k].ln_alpha;
                double const u = g[j].lx[i] + a * D; // the point's X in k's unshifted ln x
                auto const& lx = g[k].lx;
                if (u < lx.front() || u > lx.back())
                    continue;
                std::size_t hi = std::size_t(std::upper_bound(lx.begin(), lx.end(), u) - lx.begin());
                hi = std::min(std::max<std::size_t>(hi, 1), lx.size() - 1);
                std::size_t const lo = hi - 1;
                double const w = lx[hi] > lx[lo] ? (u - lx[lo]) / (lx[hi] - lx[lo]) : 0.5;
                double const yk = g[k].ly[lo] + w * (g[k].ly[hi] - g[k].ly[lo]);
                double const r0 = g[j].ly[i] - yk;
                s.s0 += r0 * r0, s.s1 += r0 * D, s.s2 += D * D, ++s.n;
                s.direct += (r0 + b * D) * (r0 + b * D);
                overlaps = true;
            }
            s.overlapping += overlaps;
        }
        if (s.overlapping - before < s.least_group_overlap)
            s.least_group_overlap = s.overlapping - before, s.least_group = j;
    }
    return s;
}

// The best b at this a and its measure; nullopt where the collapse is undefined.
struct AtA
{
    double b = 0, measure = 0;
    long long n = 0;
    int overlapping = 0;
};

// `barely` (if given) is set when the overall overlap sufficed but a group had too few points
// inside the others' ranges: the group's alpha and its count.
struct BarelyOverlapping
{
    bool seen = false;
    double alpha = 0;
    int points = 0;
};

inline std::optional<AtA> best_b(std::vector<CollapseGroup> const& g, double a, int points, CollapseOptions const& o,
                                 BarelyOverlapping* barely = nullptr)
{
    CollapseSums const s = collapse_sums(g, a);
    if (s.n < 3 || s.s2 <= 0 || double(s.overlapping) < o.min_overlap_fraction * double(points))
        return std::nullopt;
    if (s.least_group_overlap < o.min_group_overlap)
    {
        if (barely && (!barely->seen || s.least_group_overlap > barely->points))
            *barely = {true, std::exp(g[s.least_group].ln_alpha), s.least_group_overlap};
        return std::nullopt;
    }
    double const b = o.fixed_b ? *o.fixed_b : -s.s1 / s.s2;
    double const S = std::max(0.0, (s.s0 + 2 * b * s.s1 + b * b * s.s2) / double(s.n));
    return AtA{b, S, s.n, s.overlapping};
}

// The (a, b) minimising S, without errors.
inline CollapseFit minimise_collapse(std::vector<CollapseGroup> const& g, int points, CollapseOptions const& o)
{
    CollapseFit f;
    f.points = points, f.groups = int(g.size());
    BarelyOverlapping barely;
    auto eval = [&](double a) { return best_b(g, a, points, o, &barely); };
    auto no_overlap = [&](std::string where) {
        if (barely.seen)
        {
            std::ostringstream os;
            os << "the groups barely overlap " << where << ": at best, alpha " << barely.alpha << " has " << barely.points
               << " point(s) inside another group's range (min_group_overlap " << o.min_group_overlap << ")";
            return os.str();
        }
        return "the curves do not overlap " + where;
    };
    auto done = [&](double a, AtA const& r) {
        f.ok = true, f.a = a, f.b = r.b, f.terms = r.n, f.overlapping_points = r.overlapping;
        f.measure = collapse_sums(g, a, r.b).direct / double(r.n);
        return f;
    };
    if (o.fixed_a)
    {
        auto r = eval(*o.fixed_a);
        if (!r)
            return f.reason = no_overlap(o.fixed_b ? "at the fixed a and b" : "at the fixed a"), f;
        return done(*o.fixed_a, *r);
    }
    int const nodes = int(std::floor((o.a_max - o.a_min) / o.a_step + 1e-9)) + 1;
    int best = -1;
    double best_S = std::numeric_limits<double>::infinity();
    for (int k = 0; k < nodes; ++k)
        if (auto r = eval(o.a_min + k * o.a_step); r && r->measure < best_S)
            best_S = r->measure, best = k;
    if (best < 0)
        return f.reason = barely.seen ? no_overlap("anywhere in the search range of a")
                                      : "the curves overlap nowhere in the search range of a",
               f;
    // golden section on [a_best - step, a_best + step], keeping the grid's best if it stays better
    double lo = o.a_min + (best - 1) * o.a_step, hi = o.a_min + (best + 1) * o.a_step;
    lo = std::max(lo, o.a_min), hi = std::min(hi, o.a_max);
    double const phi = (std::sqrt(5.0) - 1) / 2;
    auto S_of = [&](double a) {
        auto r = eval(a);
        return r ? r->measure : std::numeric_limits<double>::infinity();
    };
    double c = hi - phi * (hi - lo), d = lo + phi * (hi - lo), Sc = S_of(c), Sd = S_of(d);
    for (int it = 0; it < 40; ++it)
    {
        if (Sc < Sd)
            hi = d, d = c, Sd = Sc, c = hi - phi * (hi - lo), Sc = S_of(c);
        else
            lo = c, c = d, Sc = Sd, d = lo + phi * (hi - lo), Sd = S_of(d);
    }
    double a_best = o.a_min + best * o.a_step;
    double const a_gold = Sc < Sd ? c : d;
    if (std::min(Sc, Sd) < best_S)
        a_best = a_gold;
    f.a_at_edge = best == 0 || best == nodes - 1;
    return done(a_best, *eval(a_best));
}

} // namespace detail

// The collapse of y(x) across the alphas of `points`, with bootstrap errors: each resample
// draws, within every alpha, as many points as it has, with replacement.
inline CollapseFit fit_collapse(std::vector<CollapsePoint> const& points, CollapseOptions const& o = {})
{
    CollapseFit bad;
    bad.points = int(points.size());
    for (auto const& p : points)
        if (!(p.alpha > 0 && p.x > 0 && p.y > 0 && std::isfinite(p.alpha) && std::isfinite(p.x) && std::isfinite(p.y)))
            return bad.reason = "a point with alpha, x or y not positive and finite", bad;
    auto const groups = detail::collapse_groups(points);
    bad.groups = int(groups.size());
    if (groups.size() < 2)
        return bad.reason = "fewer than 2 alphas", bad;
    CollapseFit f = detail::minimise_collapse(groups, int(points.size()), o);
    if (!f.ok || o.bootstrap <= 0)
        return f;

    std::mt19937_64 rng(o.seed);
    std::vector<double> as, bs;
    for (int r = 0; r < o.bootstrap; ++r)
    {
        std::vector<detail::CollapseGroup> re = groups;
        for (std::size_t k = 0; k < groups.size(); ++k)
        {
            std::uniform_int_distribution<std::size_t> pick(0, groups[k].lx.size() - 1);
            std::vector<std::size_t> idx(groups[k].lx.size());
            for (auto& i : idx)
                i = pick(rng);
            std::sort(idx.begin(), idx.end()); // the group stays sorted by ln x
            for (std::size_t m = 0; m < idx.size(); ++m)
                re[k].lx[m] = groups[k].lx[idx[m]], re[k].ly[m] = groups[k].ly[idx[m]];
        }
        CollapseFit const g = detail::minimise_collapse(re, int(points.size()), o);
        if (g.ok)
            as.push_back(g.a), bs.push_back(g.b);
    }
    f.bootstrap_total = o.bootstrap;
    f.bootstrap_ok = int(as.size());
    // half the central 68 % interval: the standard deviation for a normal spread, and not
    // blown up by the few resamples that lose a group's end points (small groups do)
    auto sd = [](std::vector<double> v) {
        std::sort(v.begin(), v.end());
        auto q = [&](double p) {
            double const r = p * double(v.size() - 1);
            std::size_t const i = std::size_t(r);
            double const w = r - double(i);
            return i + 1 < v.size() ? (1 - w) * v[i] + w * v[i + 1] : v[i];
        };
        return (q(0.8413447) - q(0.1586553)) / 2;
    };
    if (as.size() >= 2)
    {
        f.a_err = o.fixed_a ? 0.0 : sd(as);
        f.b_err = sd(bs);
    }
    return f;
}

} // namespace scpack::analysis
