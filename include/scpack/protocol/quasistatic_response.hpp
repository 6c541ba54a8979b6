#pragma once
// The quasistatic bulk and shear protocols (docs/moduli.md): from a packing, `steps` affine
// steps of strain dgamma (box/deformation.hpp), each followed by a minimisation, with the
// stress, the contact network and the minimisation record after every step; then the modulus
// is the slope of the stress against the strain over the elastic branch, fitted on the host by
// analysis/modulus_fit.hpp from strain_points(series) (kept apart: Eigen stays out of device code).
//
// It is an object over a Minimizer the caller built (any backend, precision and policy): the
// minimiser's own stopping rules judge each step, so build it with the response tolerances
// (response_minimize_params below; the rule behind them is in docs/moduli.md).
//
//   QuasistaticResponse<M> r(m, {});          // m: a Minimizer holding the packing
//   ResponseSeries bulk = r.run(box::Deformation::bulk);
//   ResponseSeries shear = r.run(box::Deformation::shear); // from the same start
//   analysis::ModulusFit K = analysis::fit_modulus(strain_points(bulk));
//
// Both series start from the same state: the packing minimised once more with the minimiser's
// tolerances (step 0 of every series), restored bit for bit before each series.

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <utility>
#include <vector>

#include "scpack/analysis/strain_point.hpp"
#include "scpack/box/deformation.hpp"
#include "scpack/core/error.hpp"
#include "scpack/minimize/status.hpp"
#include "scpack/observables/contact_stats.hpp"

namespace scpack::protocol
{

struct ResponseParams
{
    int steps = 8;              // strain steps per branch (>= 1)
    double dgamma = 1e-5;       // strain per step (> 0)
    bool both_signs = false;    // also -dgamma from the same start; the fit spans both branches
    long long max_steps_per_step = 100000; // FIRE step cap of each minimisation (docs/moduli.md)
};

// The record after one strain step (step 0: the start, minimised).
struct ResponseStep
{
    double strain = 0; // gamma: the sum of the signed increments so far
    double p = 0, p_s = 0, sigma = 0, sigma_s = 0;
    double P[3][3] = {}, P_side[3][3] = {};
    double z = 0, z_e = 0, z_s = 0, f = 0, dz = 0;
    double energy = 0;
    double volume = 0, edge = 0, box_strain = 0; // the box after this step
    long long contacts = 0, made = 0, broken = 0; // contacts, and made/broken since the step before
    minimize::Status status = minimize::Status::converged;
    long long fire_steps = 0; // FIRE steps of this step's minimisation
    double residual_force = 0, residual_torque = 0;
};

struct ResponseSeries
{
    box::Deformation kind = box::Deformation::bulk;
    double dgamma = 0;
    std::vector<ResponseStep> steps; // the +dgamma branch from step 0, then the -dgamma branch (if any)
    std::vector<int> branch;         // +1 / -1 per step (0 for step 0)
    long long fire_steps = 0;        // all minimisations of the series, step 0 included
    double wall_seconds = 0;

    // the stress a modulus is the slope of: p for bulk, sigma for shear (and its side part)
    double stress(std::size_t k) const { return kind == box::Deformation::bulk ? steps[k].p : steps[k].sigma; }
    double stress_side(std::size_t k) const
    {
        return kind == box::Deformation::bulk ? steps[k].p_s : steps[k].sigma_s;
    }
};

// The jam's parameters with the response tolerances (docs/moduli.md: the error of p and sigma
// must stay well below the change K dgamma of one step).
template <class Params> Params response_minimize_params(Params p, double residual_tol)
{
    // The paper's energy rule is met long before (E changes by ~p V dgamma per step, far
    // above its 1e-6); the force and torque residuals decide. Residual windows are many when
    // the tolerance is tight, so the stall rule waits longer.
    // Short windows: a step's minimisation needs two of them at least (the energy rule compares
    // windows), and a tight residual is best caught soon after it is met.
    p.residual_tol = decltype(p.residual_tol)(residual_tol);
    p.check_interval = std::min(p.check_interval, 100);
    p.stall_checks = std::max(p.stall_checks, 1000);
    return p;
}

// The series as the points of a modulus fit (analysis/modulus_fit.hpp).
inline std::vector<analysis::StrainPoint> strain_points(ResponseSeries const& s)
{
    std::vector<analysis::StrainPoint> pts;
    for (std::size_t k = 0; k < s.steps.size(); ++k)
        pts.push_back({s.steps[k].strain, s.stress(k), s.stress_side(k), s.branch[k], s.steps[k].broken,
                       s.steps[k].contacts});
    return pts;
}

template <class M> class QuasistaticResponse
{
  public:
    QuasistaticResponse(M& m, ResponseParams params) : m_(m), prm_(params)
    {
        SCPACK_REQUIRE(prm_.steps >= 1, "QuasistaticResponse: steps must be >= 1");
        SCPACK_REQUIRE(prm_.dgamma > 0, "QuasistaticResponse: dgamma must be > 0");
        SCPACK_REQUIRE(prm_.max_steps_per_step >= 1, "QuasistaticResponse: max_steps_per_step must be >= 1");
    }

    ResponseSeries run(box::Deformation kind)
    {
        auto const t0 = std::chrono::steady_clock::now();
        ResponseSeries s;
        s.kind = kind;
        s.dgamma = prm_.dgamma;
        prepare();
        s.steps.push_back(start_record_);
        s.branch.push_back(0);
        s.fire_steps = start_record_.fire_steps;
        for (int sign : {+1, -1})
        {
            if (sign < 0 && !prm_.both_signs)
                break;
            m_.restore(start_, start_state_);
            std::vector<std::uint64_t> prev = start_pairs_;
            for (int k = 1; k <= prm_.steps; ++k)
            {
                m_.deform(kind, typename M::Scalar(sign * prm_.dgamma));
                ResponseStep r = relax_and_record(prev);
                r.strain = sign * k * prm_.dgamma;
                s.fire_steps += r.fire_steps;
                s.steps.push_back(r);
                s.branch.push_back(sign);
            }
        }
        s.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        return s;
    }

    // The start of every series (minimised with the minimiser's tolerances), after the first run.
    ResponseStep const& start() const { return start_record_; }

    // The minimiser back at that start (minimised now if no series ran yet), its record
    // returned: the state the linear response (linear_response/) is taken at, the same bits as
    // every series' step 0.
    ResponseStep const& restore_start()
    {
        prepare();
        m_.restore(start_, start_state_);
        return start_record_;
    }

  private:
    void prepare()
    {
        if (prepared_)
            return;
        std::vector<std::uint64_t> none;
        start_record_ = relax_and_record(none);
        start_record_.made = start_record_.broken = 0;
        start_ = m_.packing();
        start_state_ = m_.resume_state();
        start_pairs_ = pairs_;
        prepared_ = true;
    }

    // Minimise from rest with a fresh FIRE state, then the observables of the result.
    ResponseStep relax_and_record(std::vector<std::uint64_t>& prev)
    {
        m_.reset_fire();
        long long const before = m_.fire_state().step;
        m_.set_max_steps(before + prm_.max_steps_per_step);
        minimize::MinimizeResult const res = m_.minimize();
        auto const contacts = m_.contacts();
        auto const packing = m_.packing();
        auto const o = observables::compute_observables(packing, contacts, double(m_.params().contact.k_n));
        ResponseStep r;
        r.p = o.p, r.p_s = o.p_s, r.sigma = o.sigma, r.sigma_s = o.sigma_s;
        for (int a = 0; a < 3; ++a)
            for (int b = 0; b < 3; ++b)
                r.P[a][b] = o.pressure_tensor[a][b], r.P_side[a][b] = o.pressure_tensor_side[a][b];
        r.z = o.z, r.z_e = o.z_e, r.z_s = o.z_s, r.f = o.f, r.dz = o.dz;
        r.energy = o.energy;
        r.volume = o.volume, r.edge = double(packing.box.edge), r.box_strain = double(packing.box.strain);
        r.contacts = o.contacts;
        r.status = res.status;
        r.fire_steps = res.steps - before;
        r.residual_force = res.residual_force, r.residual_torque = res.residual_torque;
        pairs_.clear();
        for (auto const& c : contacts) // (i, j), i < j, sorted: one key each, in order
            pairs_.push_back((std::uint64_t(std::uint32_t(c.i)) << 32) | std::uint32_t(c.j));
        std::vector<std::uint64_t> common;
        std::set_intersection(prev.begin(), prev.end(), pairs_.begin(), pairs_.end(), std::back_inserter(common));
        r.made = static_cast<long long>(pairs_.size() - common.size());
        r.broken = static_cast<long long>(prev.size() - common.size());
        prev = pairs_;
        return r;
    }

    M& m_;
    ResponseParams prm_;
    bool prepared_ = false;
    ResponseStep start_record_{};
    decltype(std::declval<M&>().packing()) start_{};
    decltype(std::declval<M&>().resume_state()) start_state_{};
    std::vector<std::uint64_t> pairs_, start_pairs_;
};

} // namespace scpack::protocol
