#pragma once
// Forward-mode automatic differentiation: a number that carries its first partial derivatives
// with respect to N chosen inputs. The contact code is templated on its scalar, so running a
// pair rule on Dual<N> gives the exact Jacobian of the forces and torques that rule applies
// (linear_response/pair_derivatives.hpp), for every registered rule, with no second
// derivative written by hand: a new rule is differentiated the day it is registered.
//
// Branches compare values only, so a derivative is that of the branch taken (one-sided at a
// kink, like the force law itself). Rounding functions (rint, floor) have derivative 0: they
// pick a periodic image or a cell, which does not move under a small displacement.
// Host code (the linear response is assembled on the host).

#include <cmath>

namespace scpack
{

template <int N> struct Dual
{
    double v = 0;      // value
    double d[N] = {};  // d v / d x_k, k < N

    Dual() = default;
    Dual(double value) : v(value) {} // a constant (every derivative 0); implicit, as literals are
    static Dual variable(double value, int k)
    {
        Dual x(value);
        x.d[k] = 1;
        return x;
    }
    explicit operator double() const { return v; }
    explicit operator int() const { return int(v); }
};

template <int N> inline Dual<N> operator-(Dual<N> a)
{
    a.v = -a.v;
    for (int k = 0; k < N; ++k)
        a.d[k] = -a.d[k];
    return a;
}
template <int N> inline Dual<N> operator+(Dual<N> a, Dual<N> const& b)
{
    a.v += b.v;
    for (int k = 0; k < N; ++k)
        a.d[k] += b.d[k];
    return a;
}
template <int N> inline Dual<N> operator-(Dual<N> a, Dual<N> const& b)
{
    a.v -= b.v;
    for (int k = 0; k < N; ++k)
        a.d[k] -= b.d[k];
    return a;
}
template <int N> inline Dual<N> operator*(Dual<N> const& a, Dual<N> const& b)
{
    Dual<N> r(a.v * b.v);
    for (int k = 0; k < N; ++k)
        r.d[k] = a.d[k] * b.v + a.v * b.d[k];
    return r;
}
template <int N> inline Dual<N> operator/(Dual<N> const& a, Dual<N> const& b)
{
    Dual<N> r(a.v / b.v);
    double const inv = 1.0 / b.v;
    for (int k = 0; k < N; ++k)
        r.d[k] = (a.d[k] - r.v * b.d[k]) * inv;
    return r;
}
template <int N> inline Dual<N>& operator+=(Dual<N>& a, Dual<N> const& b) { return a = a + b; }
template <int N> inline Dual<N>& operator-=(Dual<N>& a, Dual<N> const& b) { return a = a - b; }
template <int N> inline Dual<N>& operator*=(Dual<N>& a, Dual<N> const& b) { return a = a * b; }
template <int N> inline Dual<N>& operator/=(Dual<N>& a, Dual<N> const& b) { return a = a / b; }

// with a plain number on either side (a literal in the contact code is always wrapped in
// Real(...), but the test code and the assembly mix them)
template <int N> inline Dual<N> operator+(Dual<N> a, double b) { return a + Dual<N>(b); }
template <int N> inline Dual<N> operator+(double a, Dual<N> b) { return Dual<N>(a) + b; }
template <int N> inline Dual<N> operator-(Dual<N> a, double b) { return a - Dual<N>(b); }
template <int N> inline Dual<N> operator-(double a, Dual<N> b) { return Dual<N>(a) - b; }
template <int N> inline Dual<N> operator*(Dual<N> a, double b) { return a * Dual<N>(b); }
template <int N> inline Dual<N> operator*(double a, Dual<N> b) { return Dual<N>(a) * b; }
template <int N> inline Dual<N> operator/(Dual<N> a, double b) { return a / Dual<N>(b); }
template <int N> inline Dual<N> operator/(double a, Dual<N> b) { return Dual<N>(a) / b; }

// comparisons: by value
template <int N> inline bool operator<(Dual<N> const& a, Dual<N> const& b) { return a.v < b.v; }
template <int N> inline bool operator>(Dual<N> const& a, Dual<N> const& b) { return a.v > b.v; }
template <int N> inline bool operator<=(Dual<N> const& a, Dual<N> const& b) { return a.v <= b.v; }
template <int N> inline bool operator>=(Dual<N> const& a, Dual<N> const& b) { return a.v >= b.v; }
template <int N> inline bool operator==(Dual<N> const& a, Dual<N> const& b) { return a.v == b.v; }
template <int N> inline bool operator!=(Dual<N> const& a, Dual<N> const& b) { return a.v != b.v; }
template <int N> inline bool operator<(Dual<N> const& a, double b) { return a.v < b; }
template <int N> inline bool operator>(Dual<N> const& a, double b) { return a.v > b; }
template <int N> inline bool operator<(double a, Dual<N> const& b) { return a < b.v; }
template <int N> inline bool operator>(double a, Dual<N> const& b) { return a > b.v; }

// d sqrt(x) = dx / (2 sqrt(x)); at x = 0 (exactly parallel axes, |u_i x u_j| = 0) the
// derivative is taken as 0, the one-sided choice of the branch the code takes there.
template <int N> inline Dual<N> sqrt(Dual<N> const& a)
{
    Dual<N> r(std::sqrt(a.v));
    double const g = r.v > 0 ? 0.5 / r.v : 0.0;
    for (int k = 0; k < N; ++k)
        r.d[k] = g * a.d[k];
    return r;
}

// d atan2(y, x) = (x dy - y dx) / (x^2 + y^2)
template <int N> inline Dual<N> atan2(Dual<N> const& y, Dual<N> const& x)
{
    Dual<N> r(std::atan2(y.v, x.v));
    double const r2 = x.v * x.v + y.v * y.v;
    double const g = r2 > 0 ? 1.0 / r2 : 0.0;
    for (int k = 0; k < N; ++k)
        r.d[k] = g * (x.v * y.d[k] - y.v * x.d[k]);
    return r;
}

template <int N> inline Dual<N> rint(Dual<N> const& a) { return Dual<N>(std::rint(a.v)); }
template <int N> inline Dual<N> floor(Dual<N> const& a) { return Dual<N>(std::floor(a.v)); }

} // namespace scpack
