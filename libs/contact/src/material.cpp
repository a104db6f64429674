// Effective moduli of a pair (see material.hpp).
#include <graintrace/contact/material.hpp>

namespace graintrace::contact {

double effective_young_modulus(const Material& a, const Material& b) {
  const double nu_a = a.poisson_ratio;
  const double nu_b = b.poisson_ratio;
  return 1.0 / ((1.0 - nu_a * nu_a) / a.young_modulus() + (1.0 - nu_b * nu_b) / b.young_modulus());
}

double effective_shear_modulus(const Material& a, const Material& b) {
  return 1.0 / ((2.0 - a.poisson_ratio) / a.shear_modulus + (2.0 - b.poisson_ratio) / b.shear_modulus);
}

}  // namespace graintrace::contact
