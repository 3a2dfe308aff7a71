#pragma once
// Exact volume of a sphere inside an axis-aligned box (seed eq. 5: sigma_i,beta).
// The x-slices of the sphere are disks whose area inside the box's (y,z)
// rectangle is analytic; the remaining 1D integral over x is split at every x
// where that area stops being smooth (the slice radius reaching a face plane or
// an edge line), and each smooth piece is integrated by Gauss-Legendre after the
// substitution x = m + h sin(theta), which turns the half-integer power
// singularities at the piece ends into analytic integrands. Each piece is checked
// against its two halves and bisected until they agree to 1e-13 of r^3 (the Gauss
// rule on a smooth piece is far more accurate than that estimate: the result is
// exact to round-off; tests/couple/test_voidfraction.cpp).
#include <cmath>

namespace couple {

// Area of the disk of radius rho (centred at the origin) inside [y0,y1]x[z0,z1].
double diskRectangleArea(double rho, double y0, double y1, double z0, double z1);

// Volume of the sphere (centre c, radius r) inside the box [lo, hi].
double sphereBoxVolume(const double c[3], double r, const double lo[3], const double hi[3]);

inline double sphereVolume(double r) { return 4.0 / 3.0 * M_PI * r * r * r; }

} // namespace couple
