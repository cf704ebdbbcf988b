#include "rig/sim/contact_laws.hpp"

namespace rig::sim {

// Every family's coefficients are range-checked whichever its normal model, in this order.
void validate(const ContactParams& c, std::string_view where) {
  contact::ViscousDamping::check(c, where);
  contact::TangentialSpring::check(c, where);
  contact::RollingResistance::check(c, where);
  contact::EepaNormal::check(c, where);
  contact::ViscousOverstress::check(c, where);
  if (c.model == NormalModel::hertz_mindlin) contact::HertzNormal::check(c, where);
}

namespace {
template <class Normal>
ContactModel<Normal> build(const ContactParams& c, std::string_view where, double dt_s) {
  ContactModel<Normal> m;
  m.normal = Normal(c, where);
  m.tangential = contact::TangentialSpring(c, where);
  m.rolling = contact::RollingResistance(c, where);
  m.damping = contact::ViscousDamping(c, where);
  m.overstress = contact::ViscousOverstress(c, where, dt_s);
  return m;
}
}  // namespace

ContactLaw make_law(const ContactParams& c, std::string_view where, double dt_s) {
  validate(c, where);
  if (c.model == NormalModel::hertz_mindlin) return build<contact::HertzNormal>(c, where, dt_s);
  return build<contact::EepaNormal>(c, where, dt_s);
}

double effective_youngs_pa(const Material& a, const Material& b) {
  return 1.0 / ((1.0 - a.poisson * a.poisson) / a.youngs_modulus_pa() +
                (1.0 - b.poisson * b.poisson) / b.youngs_modulus_pa());
}
double effective_shear_pa(const Material& a, const Material& b) {
  return 1.0 / ((2.0 - a.poisson) / a.shear_modulus_pa + (2.0 - b.poisson) / b.shear_modulus_pa);
}

}  // namespace rig::sim
