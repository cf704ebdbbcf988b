#pragma once
// What a normal law returns at one step: the spring force and what the tangential limit
// needs of it.
namespace rig::sim::contact {

struct NormalForce {
  double force_n = 0.0;     // f_hys, compression positive (EEPA: f0 included), no damping
  double pull_off_n = 0.0;  // |f_min| = |f0| + (3/2)πΔγa: the most tensile force the contact
                            // can carry now; the Coulomb limit is μ(f_hys + |f_min|)
  double k_adh = 0.0;       // EEPA adhesive stiffness used, N/m^X (0 off the adhesive branch)
};

}  // namespace rig::sim::contact
