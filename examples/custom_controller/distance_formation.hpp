#pragma once
// A distance-based formation law from outside the report: gradient control on inter-agent
// distances (Krick, Broucke and Francis 2009; Oh, Park and Ahn's 2015 survey, section 4):
//
//   u_i = -k * sum_j (|p_i - p_j|^2 - d_ij^2) (p_i - p_j)
//
// over the in-neighbours j agent i hears. Agent i needs no common frame and no reference: only the
// relative positions of its neighbours and the desired distances d_ij, here |h_i - h_j| from the
// formation offsets its neighbours send in their messages (any translate or rotation of the
// shape is a solution).

#include <cohort/control/law.hpp>

namespace custom_controller {

// The law as cohort registers it: name "distance_formation", parameters k and deadband.
cohort::Law distance_formation_law();

}  // namespace custom_controller
