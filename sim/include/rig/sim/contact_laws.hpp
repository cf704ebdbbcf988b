#pragma once
// The contact model of the DEM twin, one sub-model per header under rig/sim/contact/
// (paper §2.4, eqs. 1–5; Thakur et al. 2014 for EEPA): normal law (EEPA, Hertz), viscous
// normal damping, tangential spring, rolling resistance, composed per family in
// contact_model.hpp. Compression positive, δ = overlap (m), f0 <= 0. Pure and inline: the
// simulation calls them from its inner loop; coefficients are validated once, when a
// family's model is built (make_law).
#include "rig/sim/contact/contact_model.hpp"
#include "rig/sim/params.hpp"

namespace rig::sim {

using contact::hertz_k1;
using EepaForce = contact::NormalForce;

// E* and G* of a pair (Hertz, Mindlin): 1/E* = (1−ν1²)/E1 + (1−ν2²)/E2,
// 1/G* = (2−ν1)/G1 + (2−ν2)/G2.
double effective_youngs_pa(const Material& a, const Material& b);
double effective_shear_pa(const Material& a, const Material& b);

}  // namespace rig::sim
