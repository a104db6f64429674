// Physical conventions, written once (DESIGN.md §3).
//
// - SI units everywhere, in memory and in files; every dataset carries a `unit` attribute.
// - Stress is compression-positive: sigma = (1/V) [ sum_contacts l (x) f + sum_bodies m v' (x) v' ]
//   with f the force body p exerts on body q and l = x_q - x_p through the periodic image;
//   p = tr(sigma)/3, q = sigma_11 - (sigma_22 + sigma_33)/2.
// - Strain follows the paper: compression is eps_11 < 0; plots show -eps_11. The cell's
//   velocity gradient L integrates to logarithmic (true) strain: eps_ii = ln(H_ii / H0_ii).
// - Cell: matrix H whose columns are the lattice vectors; H' = L H. Particle velocities are
//   fluctuations v' about the affine field L x; across a periodic image the relative velocity
//   gains L (H n) for the image shift n.
// - Inertial number (paper): I = gamma_dot sqrt(m / (p d)), d = D50, m the mass of a sphere
//   of diameter D50, gamma_dot = |eps_dot_11 - eps_dot_33|.
#pragma once

namespace graintrace::units {
inline constexpr double millimetre = 1e-3;  ///< m
inline constexpr double kilopascal = 1e3;   ///< Pa
inline constexpr double gigapascal = 1e9;   ///< Pa
}  // namespace graintrace::units
