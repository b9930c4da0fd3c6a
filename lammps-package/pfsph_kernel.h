/* -*- c++ -*- ----------------------------------------------------------
   pfsph - pairwise-force SPH for LAMMPS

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

// shape function w(q), q = 3 r / h
inline double kernel_shape(double q)
{
  if (q >= 3.0) return 0.0;
  double w = pow5(3.0 - q);
  if (q < 2.0) w -= 6.0 * pow5(2.0 - q);
  if (q < 1.0) w += 15.0 * pow5(1.0 - q);
  return w;
}

// dw/dq
inline double kernel_shape_dq(double q)
{
  if (q >= 3.0) return 0.0;
  double dw = -5.0 * pow4(3.0 - q);
  if (q < 2.0) dw += 30.0 * pow4(2.0 - q);
  if (q < 1.0) dw -= 75.0 * pow4(1.0 - q);
  return dw;
}

// w(q) and dw/dq together (shares the powers)
inline void kernel_shape_and_dq(double q, double &w, double &dw)
{
  w = dw = 0.0;
  if (q >= 3.0) return;
  double t = 3.0 - q, t4 = pow4(t);
  w = t4 * t;
  dw = -5.0 * t4;
  if (q < 2.0) {
    t = 2.0 - q;
    t4 = pow4(t);
    w -= 6.0 * t4 * t;
    dw += 30.0 * t4;
    if (q < 1.0) {
      t = 1.0 - q;
      t4 = pow4(t);
      w += 15.0 * t4 * t;
      dw -= 75.0 * t4;
    }
  }
}

// integral of w from q to 3 (the kernel's tail), used for the cohesion energy
inline double kernel_shape_tail(double q)
{
  if (q >= 3.0) return 0.0;
  double t = pow6(3.0 - q);
  if (q < 2.0) t -= 6.0 * pow6(2.0 - q);
  if (q < 1.0) t += 15.0 * pow6(1.0 - q);
  return t / 6.0;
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
