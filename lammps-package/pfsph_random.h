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
   Counter-based random numbers for the thermal noise of pair_style pfsph.

   The generator is Philox4x32 with 10 rounds (Salmon, Moraes, Dror & Shaw,
   "Parallel random numbers: as easy as 1, 2, 3", SC11): a bijection of a
   128-bit counter under a 64-bit key.  The noise of a pair at a step is a
   pure function of (seed, step, the pair's two atom IDs), so it does not
   depend on which rank or thread computes the pair, on the order of the
   pairs, or on how many random numbers were drawn before.  There is no
   state to save in a restart file.

   Layout of one draw:
     key     (seed, high 32 bits of both IDs folded together: id_high_word)
     counter (low 32 bits of the smaller ID, of the larger ID,
              low and high 32 bits of the step)
   IDs below 2^32 (every -DLAMMPS_SMALLBIG build, and BIGBIG runs with
   fewer than 4 billion atoms) give distinct counters for distinct pairs and
   steps.  The functions are plain arithmetic on 32/64-bit integers, so the
   compiler vectorises them inside the pair loop's SIMD block.
------------------------------------------------------------------------- */

#ifndef PFSPH_RANDOM_H
#define PFSPH_RANDOM_H

#include <cstdint>

namespace PFSPH {

// the multipliers and Weyl increments of Philox4x32 (SC11, table 2)
static constexpr uint32_t PHILOX_M0 = 0xD2511F53u, PHILOX_M1 = 0xCD9E8D57u;
static constexpr uint32_t PHILOX_W0 = 0x9E3779B9u, PHILOX_W1 = 0xBB67AE85u;
static constexpr int PHILOX_ROUNDS = 10;

// c <- Philox4x32-10(c, k), in place
inline void philox4x32(uint32_t &c0, uint32_t &c1, uint32_t &c2, uint32_t &c3, uint32_t k0,
                       uint32_t k1)
{
  for (int round = 0; round < PHILOX_ROUNDS; round++) {
    const uint64_t p0 = (uint64_t) PHILOX_M0 * c0;
    const uint64_t p1 = (uint64_t) PHILOX_M1 * c2;
    const uint32_t hi0 = (uint32_t) (p0 >> 32), lo0 = (uint32_t) p0;
    const uint32_t hi1 = (uint32_t) (p1 >> 32), lo1 = (uint32_t) p1;
    c0 = hi1 ^ c1 ^ k0;
    c1 = lo1;
    c2 = hi0 ^ c3 ^ k1;
    c3 = lo0;
    k0 += PHILOX_W0;
    k1 += PHILOX_W1;
  }
}

// a 32-bit word to a number of mean 0 and variance 1, uniform on (-sqrt 3, sqrt 3):
// (w + 1/2) / 2^32 is uniform on (0, 1), never 0 or 1
inline double unit_variance_uniform(uint32_t w)
{
  constexpr double SQRT3 = 1.7320508075688772935;
  constexpr double TWO_POW_M32 = 1.0 / 4294967296.0;
  return SQRT3 * (2.0 * (((double) w + 0.5) * TWO_POW_M32) - 1.0);
}

// the key word of the high 32 bits of two 64-bit atom IDs (0 below 2^32)
inline uint32_t id_high_word(uint64_t a, uint64_t b)
{
  return (uint32_t) (a >> 32) ^ ((uint32_t) (b >> 32) * 0x10001u);
}

// the three 32-bit words of the random vector of the pair of atom IDs a < b
// (their low 32 bits; `high` = id_high_word(a, b)) at step `step` under seed
// `seed`.  unit_variance_uniform() turns each into a number of mean 0 and
// variance 1, and the bitwise complement of a word into exactly the negative
// of that number (the vector as seen from atom b)
inline void pair_noise_words(uint32_t seed, uint32_t high, uint32_t a, uint32_t b, uint64_t step,
                             uint32_t &x, uint32_t &y, uint32_t &z)
{
  uint32_t c0 = a, c1 = b, c2 = (uint32_t) step, c3 = (uint32_t) (step >> 32);
  philox4x32(c0, c1, c2, c3, seed, high);
  x = c0;
  y = c1;
  z = c2;
}

}    // namespace PFSPH

#endif
