#pragma once
// A contact family's model: a normal law composed with damping, tangential spring and
// rolling resistance, in the manner of LIGGGHTS/LAMMPS granular sub-models. The normal law
// is a template parameter so the kernel (sim/src/contact_kernel.hpp) is instantiated per
// law: no virtual call in the inner loop. Adding a normal law = one header here with the
// interface of EepaNormal / HertzNormal, one entry in ContactLaw and make_law, its test.
#include <string_view>
#include <variant>

#include "rig/sim/contact/eepa_normal.hpp"
#include "rig/sim/contact/hertz_normal.hpp"
#include "rig/sim/contact/rolling_resistance.hpp"
#include "rig/sim/contact/tangential_spring.hpp"
#include "rig/sim/contact/viscous_overstress.hpp"
#include "rig/sim/contact/viscous_damping.hpp"

namespace rig::sim {

template <class Normal>
struct ContactModel {
  Normal normal;
  contact::ViscousDamping damping;
  contact::TangentialSpring tangential;
  contact::RollingResistance rolling;
  contact::ViscousOverstress overstress;  // off unless ContactParams::overstress_ratio > 0
};
using EepaContact = ContactModel<contact::EepaNormal>;
using HertzMindlinContact = ContactModel<contact::HertzNormal>;

// The model of one family, chosen by ContactParams::model; the simulation visits it once
// per force loop, not per contact.
using ContactLaw = std::variant<EepaContact, HertzMindlinContact>;

// Validates `c` (throws std::invalid_argument naming `where`.key) and builds its model for a
// simulation of time step dt_s (needed only by the viscous overstress's integrator).
ContactLaw make_law(const ContactParams& c, std::string_view where, double dt_s = 0.0);

}  // namespace rig::sim
