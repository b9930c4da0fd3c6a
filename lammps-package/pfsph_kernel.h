/* -*- c++ -*- ----------------------------------------------------------
   pfsph - pairwise-force SPH for LAMMPS
   SPDX-License-Identifier: GPL-2.0-only
   Copyright (C) the pfsph contributors

   This file is part of pfsph.  You may use, change and share it under the
   terms of the GNU General Public License version 2 only (not any later
   version); it comes with no warranty of any kind.  The licence is declared
   in the project's pyproject.toml.
------------------------------------------------------------------------- */

/* ----------------------------------------------------------------------
   The fourth-order (quintic) kernel of Kordilla, Tartakovsky & Geyer (2013),
   eq. 5.  This header is the one C++ implementation of the kernel; every
   pfsph style uses it.

   With q = 3 r / h (support h):
     w(q)   = (3-q)^5 - 6 (2-q)^5 [q<2] + 15 (1-q)^5 [q<1],   0 for q >= 3
     W(r,h) = alpha(h) w(q),    alpha(h) = 9 / (40 pi h^3)
   alpha(h) makes the volume integral of W equal to one (eq. 3); the paper
   prints 81/(359 pi), which is 0.28 % off (docs/model.md).
------------------------------------------------------------------------- */

#ifndef PFSPH_KERNEL_H
#define PFSPH_KERNEL_H

#include <cmath>

namespace PFSPH {

// 9/(40 pi): normalisation of w(3r/h) over 3-d space, in units of 1/h^3
static constexpr double KERNEL_NORM_3D = 9.0 / (40.0 * 3.14159265358979323846);

// 1/h^3 scaled normalisation of a kernel with support h
inline double kernel_alpha(double h)
{
  return KERNEL_NORM_3D / (h * h * h);
}

inline double pow5(double x)
{
  const double x2 = x * x;
  return x2 * x2 * x;
}

inline double pow4(double x)
{
  const double x2 = x * x;
  return x2 * x2;
}

inline double pow6(double x)
{
  const double x3 = x * x * x;
  return x3 * x3;
}

// The polynomial pieces are evaluated with clamped arguments, max(k - q, 0),
// instead of branches on q: neighbour distances are random, so branches
// would be mispredicted about half of the time in the pair loops.
inline double clamp_zero(double x)
{
  return 0.5 * (x + std::fabs(x));    // exact, and compiles without a branch
}

// shape function w(q), q = 3 r / h
inline double kernel_shape(double q)
{
  const double t3 = clamp_zero(3.0 - q), t2 = clamp_zero(2.0 - q), t1 = clamp_zero(1.0 - q);
  return pow5(t3) - 6.0 * pow5(t2) + 15.0 * pow5(t1);
}

// dw/dq
inline double kernel_shape_dq(double q)
{
  const double t3 = clamp_zero(3.0 - q), t2 = clamp_zero(2.0 - q), t1 = clamp_zero(1.0 - q);
  return -5.0 * pow4(t3) + 30.0 * pow4(t2) - 75.0 * pow4(t1);
}

// w(q) and dw/dq together (shares the powers)
inline void kernel_shape_and_dq(double q, double &w, double &dw)
{
  const double t3 = clamp_zero(3.0 - q), t2 = clamp_zero(2.0 - q), t1 = clamp_zero(1.0 - q);
  const double p3 = pow4(t3), p2 = pow4(t2), p1 = pow4(t1);
  w = p3 * t3 - 6.0 * p2 * t2 + 15.0 * p1 * t1;
  dw = -5.0 * p3 + 30.0 * p2 - 75.0 * p1;
}

// integral of w from q to 3 (the kernel's tail), used for the cohesion energy
inline double kernel_shape_tail(double q)
{
  const double t3 = clamp_zero(3.0 - q), t2 = clamp_zero(2.0 - q), t1 = clamp_zero(1.0 - q);
  return (pow6(t3) - 6.0 * pow6(t2) + 15.0 * pow6(t1)) / 6.0;
}

// kernel with support h: value, radial derivative, and integral of W from r to h
struct Kernel {
  double h = 1.0;
  double alpha = kernel_alpha(1.0);
  double q_per_r = 3.0;    // 3/h

  Kernel() = default;
  Kernel(double support, double norm) : h(support), alpha(norm), q_per_r(3.0 / support) {}

  double value(double r) const { return alpha * kernel_shape(q_per_r * r); }
  double derivative(double r) const { return alpha * q_per_r * kernel_shape_dq(q_per_r * r); }
  double tail(double r) const { return alpha * kernel_shape_tail(q_per_r * r) / q_per_r; }
};

}    // namespace PFSPH

#endif
