#pragma once
// Minimizer<Backend, Real, Policy>: FIRE (or another policy, policy.hpp) on one packing, on a
// backend (backends/scpack/backends/backend_concept.hpp; openmp.hpp is the reference). It
// composes the parts that each own one job:
//   ParticleState    the rods' device arrays, upload/download, batch snapshot (particle_state.hpp)
//   VerletList       cell grid, list buffers, capacities, overflow, skin test (neighbor/verlet_list.hpp)
//   RodPermutation   the rods' order in memory (neighbor/rod_order.hpp)
//   StepPasses       the launches of one step (step_passes.hpp)
//   MinimizeParams   the knobs and their validation (minimizer_params.hpp)
// and keeps what ties them together: the run loop, the stopping rules (docs/conventions.md,
// "Stopping rules and statuses"), checkpoint and resume, and the box deformations.
//
// The host looks at the device state once per `check_interval` steps: that is when overflow
// flags are handled (restore the batch's snapshot, grow, repeat) and convergence is judged.

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <functional>
#include <optional>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "scpack/backends/backend_concept.hpp"
#include "scpack/box/deform_centres.hpp"
#include "scpack/core/error.hpp"
#include "scpack/kernels/contact_tally.hpp"
#include "scpack/minimize/minimizer_params.hpp"
#include "scpack/minimize/particle_state.hpp"
#include "scpack/minimize/status.hpp"
#include "scpack/minimize/step_passes.hpp"
#include "scpack/neighbor/rod_order.hpp"
#include "scpack/neighbor/verlet_list.hpp"
#include "scpack/observables/contact_list.hpp"
#include "scpack/packing.hpp"

namespace scpack::minimize
{

// Saved minimiser state beyond the packing itself: enough to continue bit-identically.
template <class Real> struct ResumeState
{
    FireState<Real> fire{};
    double energy_at_last_check = -1; // < 0: no check yet
    double energy_start = -1;
    int stall_count = 0;
    long long rebuilds = 0;
};

template <class Backend, class Real = double, class Policy = Fire<Real>> class Minimizer
{
    SCPACK_CHECK_BACKEND(Backend);

  public:
    using Params = MinimizeParams<Real, Policy>;
    using Scalar = Real;
    using Contact = kernels::ContactRecord<Real>;
    using RodOrder = neighbor::RodOrder;
    static constexpr std::size_t kSortMinRods = neighbor::kSortMinRods;
    template <class T> using DVec = typename Backend::template vector<T>;

    // Throws scpack::Error for a bad parameter (Params::validate) or packing.
    Minimizer(Backend backend, Packing<Real> const& packing, Params params)
        : be_(std::move(backend)), prm_(params), auto_skin_(params.skin == Real(0))
    {
        prm_.validate();
        upload(packing);
        resume_.fire = Policy::initial_state(prm_.policy, prm_.dt);
        be_.write(be_.data(fire_), resume_.fire);
        initial_forces();
    }

    Backend const& backend() const { return be_; }
    Params const& params() const { return prm_; } // skin: the one in use (automatic resolved)
    void set_max_steps(long long s) { prm_.max_steps = s; }
    std::size_t size() const { return rods_.size(); }
    box::PeriodicBox<Real> const& box() const { return box_; }

    // Run FIRE from the current state until a stopping rule fires.
    MinimizeResult minimize(std::function<void(Progress const&)> const& progress = {},
                            std::function<void(Minimizer&)> const& on_check = {})
    {
        using clock = std::chrono::steady_clock;
        auto const t0 = clock::now();
        long long const step0 = be_.read(be_.data(fire_)).step;
        MinimizeResult res;
        long long const n = static_cast<long long>(size());
        if (resume_.energy_start < 0)
            resume_.energy_start = double(be_.read(be_.data(fire_)).energy);
        // a configuration without overlaps is unjammed before any step
        FireState<Real> fs = be_.read(be_.data(fire_));
        // on_check(*this) runs after each check window's decisions, when the run goes on:
        // resume_state() there is a clean checkpoint.
        while (true)
        {
            if (double(fs.energy) / double(n) < double(prm_.energy_floor))
            {
                ends(res, Status::unjammed, "E/N below the energy floor: the packing is not jammed");
                break;
            }
            if (fs.step >= prm_.max_steps)
            {
                ends(res, Status::not_converged, "step cap reached before the stopping criteria were met");
                break;
            }
            int const batch = int(std::min<long long>(prm_.check_interval, prm_.max_steps - fs.step));
            run_batch(batch);
            fs = be_.read(be_.data(fire_));
            if (progress)
            {
                double const el = std::chrono::duration<double>(clock::now() - t0).count();
                progress({fs.step, double(fs.energy) / double(n), double(fs.ekin) / double(n),
                          std::sqrt(double(fs.max_force2)), double(fs.dt), el});
            }
            if (check_stop(fs, res))
                break;
            // A fresh list and forces at every check boundary: a resumed run rebuilds there too,
            // and on CUDA the force sums' order depends on the list layout (threads of a tile
            // split the list), so this keeps resumed and uninterrupted runs bit-identical.
            sort_rods(); // cell order of the current positions (large N): a pure function of
                         // them, so a resumed run, which sorts on restore, stays bit-identical
            refresh_forces();
            // every decision of this check is made: the state is a clean resume point
            if (on_check)
                on_check(*this);
            if (caller_end_)
            {
                ends(res, caller_end_->first, caller_end_->second);
                caller_end_.reset();
                break;
            }
        }
        fs = be_.read(be_.data(fire_));
        fill_residuals(fs, res);
        res.steps = fs.step;
        res.energy = double(fs.energy);
        res.ekin = double(fs.ekin);
        res.dt = double(fs.dt);
        res.resets = fs.resets;
        res.rebuilds = rebuilds();
        res.wall_seconds = std::chrono::duration<double>(clock::now() - t0).count();
        res.steps_per_second = res.wall_seconds > 0 ? double(fs.step - step0) / res.wall_seconds : 0;
        return res;
    }

    // From an on_check: end after this window with `s`, `why` (pressure_target.hpp's early verdict).
    void end_after_this_check(Status s, std::string why) { caller_end_.emplace(s, std::move(why)); }

    // The stopping rules, applied once per check window; true when the run ends (res filled).
    bool check_stop(FireState<Real> const& fs, MinimizeResult& res)
    {
        double const n = double(size());
        double const e = double(fs.energy);
        double const e_prev = resume_.energy_at_last_check;
        resume_.energy_at_last_check = e;
        if (!std::isfinite(e) || !std::isfinite(double(fs.max_force2)) || !std::isfinite(double(fs.max_torque2)))
            return ends(res, Status::diverged,
                        "non-finite energy or force: the time step is far too large or the input is broken");
        std::ostringstream os;
        if (double(fs.max_move) > double(prm_.max_move) * double(extent_.d_min))
        {
            os << "a rod moved " << double(fs.max_move) << " in one step (more than " << double(prm_.max_move)
               << " d_min): the time step is far too large";
            return ends(res, Status::diverged, os.str());
        }
        if (resume_.energy_start > 0 && e > double(prm_.blowup_factor) * resume_.energy_start)
        {
            os << "energy grew from " << resume_.energy_start << " to " << e << ": the dynamics diverged";
            return ends(res, Status::diverged, os.str());
        }
        if (e / n < double(prm_.energy_floor))
            return false; // reported as unjammed at the top of the loop (before dt: with no
                          // contacts left P = 0 and FIRE halves dt every step)
        if (double(fs.dt) < double(prm_.dt_stall) * double(prm_.dt))
            return ends(res, Status::stalled, "FIRE time step collapsed");
        bool const paper_criterion = e_prev > 0 && std::abs(e - e_prev) < double(prm_.energy_rel_tol) * e_prev &&
                                     double(fs.ekin) / n < double(prm_.ekin_tol);
        if (!paper_criterion)
        {
            resume_.stall_count = 0;
            return false;
        }
        fill_residuals(fs, res);
        if (res.residual_force < double(prm_.residual_tol) && res.residual_torque < double(prm_.residual_tol))
            return ends(res, Status::converged, "paper's criterion and force/torque residuals met");
        if (++resume_.stall_count >= prm_.stall_checks)
            return ends(res, Status::stalled, "energy and kinetic energy settled but force/torque residuals did not drop");
        return false;
    }

    // Advance exactly `steps` FIRE steps, with no stopping rule (benchmarks, tests).
    void run_steps(long long steps)
    {
        while (steps > 0)
        {
            int const b = int(std::min<long long>(steps, prm_.check_interval));
            run_batch(b);
            steps -= b;
        }
    }

    // Current configuration (positions, orientations, velocities, angular momenta).
    Packing<Real> packing() const { return rods_.download(be_, box_); }

    // Forces and torques of the current configuration (host copies).
    void forces(std::vector<Vec3<Real>>& f, std::vector<Vec3<Real>>& t) const { rods_.download_forces(be_, f, t); }

    // The rods' order in device memory (neighbor/rod_order.hpp); outputs are in the caller's
    // order whatever it is.
    void set_rod_order(RodOrder o)
    {
        rod_order_ = o;
        if (cell_sorted_layout())
            sort_rods();
        else if (!rods_.order().is_identity() && rods_.reorder(be_, neighbor::identity_order(size())))
            list_.flag_rebuild(be_);
        refresh_forces();
    }
    bool cell_sorted_layout() const { return neighbor::cell_sorted_layout(rod_order_, size()); }

    FireState<Real> fire_state() const { return be_.read(be_.data(fire_)); }
    ResumeState<Real> resume_state() const
    {
        ResumeState<Real> r = resume_;
        r.fire = fire_state();
        r.rebuilds = rebuilds();
        return r;
    }

    // Neighbour-list rebuilds so far (carried across restore()).
    long long rebuilds() const { return list_.rebuilds(be_); }

    // Skip stencil cells that cannot hold a neighbour; reject candidates by their centre's
    // distance from the backbone before the exact distance; on the OpenMP backend, build from
    // sub-segment cells (no effect elsewhere). All default, all exact (the same neighbours):
    // off only to compare and measure. The list is rebuilt as the new setting builds it.
    void set_cell_culling(bool on) { set_list_option(&neighbor::VerletList<Backend, Real>::set_cell_culling, on); }
    void set_tip_prefilter(bool on) { set_list_option(&neighbor::VerletList<Backend, Real>::set_tip_prefilter, on); }
    void set_segment_cells(bool on) { set_list_option(&neighbor::VerletList<Backend, Real>::set_segment_cells, on); }

    // Continue from a saved state (checkpoint) bit-exactly: the arrays are uploaded as saved
    // (no wrapping, renormalisation or axial projection, which are not idempotent to the last
    // bit), axes are recomputed from the quaternions exactly as the drift kernel does, and
    // forces are recomputed (the same bits: the list, and so the sum, is in the deterministic
    // stencil-scan order of the rebuild).
    void restore(Packing<Real> const& p, ResumeState<Real> const& r)
    {
        upload(p, /*canonicalise=*/false);
        resume_ = r;
        list_.set_rebuild_count(be_, r.rebuilds);
        be_.write(be_.data(fire_), r.fire);
        initial_forces();
        be_.write(be_.data(fire_), r.fire); // keep the saved decision; refresh nothing but the arrays
    }

    // Every contact of the current configuration (i < j, caller's indices; observables/
    // contact_list.hpp). `rule` overrides the near-parallel rule, e.g. to report the
    // exact-geometry contacts beside the model's.
    std::vector<Contact> contacts(geometry::NearParallelRule const* rule = nullptr)
    {
        contact::ContactParams<Real> cp = prm_.contact;
        if (rule)
            cp.near_parallel.rule = *rule;
        return observables::list_contacts(be_, size(), rods_.view(be_), list_.view(be_), box_, cp, rods_.order());
    }

    // One affine step of the box and the centres on the device (box/deform_centres.hpp): the
    // rods are left at rest, the cell grid follows the box, and forces and the energy are
    // those of the deformed configuration. The FIRE state (dt, alpha) is kept: reset_fire()
    // restarts it.
    void deform(box::Deformation kind, Real dgamma)
    {
        ParticleView<Real> const v = rods_.view(be_);
        box_ = box::deform_centres(be_, box::AffineStep<Real>{kind, dgamma}, box_, pair_reach(), size(), v.pos, v.vel,
                                   v.angmom);
        setup_list(); // the grid follows the box
        sort_rods();
        initial_forces();
    }

    // Affine volume change dV/V = -dgamma; affine simple shear x += dgamma y (Lees-Edwards).
    void compress(Real dgamma) { deform(box::Deformation::bulk, dgamma); }
    void shear(Real dgamma) { deform(box::Deformation::shear, dgamma); }

    // Restart FIRE (dt, alpha) after a deformation, keeping the step counter.
    void reset_fire()
    {
        FireState<Real> const fs = fire_state();
        FireState<Real> f0 = Policy::initial_state(prm_.policy, prm_.dt);
        f0.step = fs.step;
        f0.energy = fs.energy;
        be_.write(be_.data(fire_), f0);
        resume_.energy_at_last_check = -1;
        resume_.energy_start = -1;
        resume_.stall_count = 0;
    }

    int neighbor_capacity() const { return list_.capacity(); }
    long long neighbor_entries() { return list_.entries(be_); } // pair evaluations per force pass
    neighbor::CellGrid<Real> const& grid() const { return list_.grid(); }

    // Largest centre distance at which two rods can be listed as neighbours.
    Real pair_reach() const { return extent_.reach_without_skin() + prm_.skin; }

  private:
    template <class Set> void set_list_option(Set set, bool on)
    {
        (list_.*set)(on);
        refresh_forces();
    }
    // Record why the run ends; true, for `return ends(...)` in the stopping rules.
    static bool ends(MinimizeResult& res, Status s, std::string message)
    {
        res.status = s;
        res.message = std::move(message);
        return true;
    }

    StepPasses<Backend, Real, Policy> passes()
    {
        return {be_, rods_, list_, box_, prm_, be_.data(fire_), be_.data(sums_)};
    }

    // A new packing, or a checkpoint's (canonicalise = false: ParticleState::upload).
    void upload(Packing<Real> const& p, bool canonicalise = true)
    {
        extent_ = rod_extent(p);
        box_ = p.box;
        if (auto_skin_)
            prm_.skin = automatic_skin(extent_.reach_without_skin(), box_);
        require_minimum_image(extent_, box_, prm_.skin);
        rods_.upload(be_, p, prm_.mass, canonicalise);
        rods_.copy_centres_and_axes(be_, list_.reference_pos_array(), list_.reference_axis_array());
        be_.resize(fire_, 1);
        be_.resize(sums_, 1);
        be_.resize(tally_, 1);
        setup_list();
        sort_rods();
    }

    // The list's grid and buffers follow the box and the rods.
    void setup_list() { list_.setup(be_, box_, size(), extent_.h_max, extent_.d_max, prm_.skin); }

    // Cell order of the current positions (if the layout is cell-sorted): a pure function of
    // them, so a resumed run, which sorts on restore, stays bit-identical.
    void sort_rods()
    {
        if (!cell_sorted_layout())
            return;
        if (rods_.reorder(be_, neighbor::cell_order(list_.grid(), rods_.caller_positions(be_))))
            list_.flag_rebuild(be_); // list indices are slots: the caller refreshes forces after this
    }

    // Forces, torques and energies of the current configuration with a fresh neighbour list
    // (no time step, FIRE state untouched); initial_forces() also sets the FIRE state's energy
    // and largest force and torque from them.
    void refresh_forces() { passes().refresh_forces(); }
    void initial_forces() { passes().initial_forces(); }

    // `count` steps; on a buffer overflow the batch is repeated from its snapshot.
    void run_batch(int count)
    {
        rods_.snapshot(be_);
        be_.copy(fire_, saved_fire_);
        while (true)
        {
            be_.run_steps(count, list_.generation(), [this] { passes().step(); });
            if (!list_.grow_if_overflowed(be_))
                return;
            rods_.restore_snapshot(be_);
            be_.copy(saved_fire_, fire_);
        }
    }

    void fill_residuals(FireState<Real> const& fs, MinimizeResult& res)
    {
        kernels::ContactTally<Real> const t = passes().contact_tally(be_.data(tally_));
        set_residuals(res, double(fs.max_force2), double(fs.max_torque2), t.contacts, double(t.force_sum), extent_.lever);
    }

    Backend be_;
    Params prm_;
    bool auto_skin_ = false; // skin chosen per box in upload()
    box::PeriodicBox<Real> box_{};
    RodExtent<Real> extent_{};
    ParticleState<Backend, Real> rods_;
    neighbor::VerletList<Backend, Real> list_;
    RodOrder rod_order_ = RodOrder::automatic;
    ResumeState<Real> resume_{};
    DVec<FireState<Real>> fire_, saved_fire_;
    DVec<StepSums<Real>> sums_;
    DVec<kernels::ContactTally<Real>> tally_;
    std::optional<std::pair<Status, std::string>> caller_end_; // end_after_this_check
};

} // namespace scpack::minimize
