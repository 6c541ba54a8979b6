#pragma once
// Umbrella header of the scpack core (no backend): include a backend from
// backends/scpack/backends/ beside it to run anything.
//
// Where things are:
//   segment distance, near-parallel blend   geometry/segment_distance.hpp
//   contact force, torque, energy           contact/harmonic_contact.hpp, contact/pair_geometry.hpp
//   the conservative near-parallel rule     contact/two_point_rule.hpp
//   the pair rules, the loop over contacts  contact/pair_rules.hpp, contact/contact_visitor.hpp
//   periodic / Lees-Edwards box             box/periodic_box.hpp
//   neighbour search                        neighbor/cell_grid.hpp, neighbor/verlet_list.hpp,
//                                           kernels/neighbor_kernels.hpp
//   rigid-body step (quaternions)           kernels/rigid_body.hpp, kernels/integrate.hpp
//   FIRE step and stopping rules            minimize/fire.hpp, minimize/minimizer.hpp
//   the minimiser's knobs and their checks  minimize/minimizer_params.hpp
//   pressure tensor, <delta^2>, E           observables/contact_stats.hpp
//   z, z_e, f, z_c, dz, rattlers (counting) observables/coordination.hpp
//   the exact geometry's view of a packing  observables/exact_geometry.hpp

#include "scpack/box/periodic_box.hpp"
#include "scpack/contact/harmonic_contact.hpp"
#include "scpack/contact/pair_rules.hpp"
#include "scpack/contact/two_point_rule.hpp"
#include "scpack/geometry/segment_distance.hpp"
#include "scpack/geometry/spherocylinder.hpp"
#include "scpack/init/random_packing.hpp"
#include "scpack/minimize/fire.hpp"
#include "scpack/minimize/fire2.hpp"
#include "scpack/minimize/minimizer.hpp"
#include "scpack/observables/contact_stats.hpp"
#include "scpack/observables/exact_geometry.hpp"
#include "scpack/packing.hpp"
#include "scpack/version.hpp"
