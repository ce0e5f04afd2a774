#pragma once
// A sum that does not depend on the order of its terms: each term in fixed point (units of
// 2^-64, a 128-bit integer), so that adding them in any order, on any number of threads or
// ranks, gives the same bits. It serves the figures that a decision depends on (the iterative
// solvers' mean errors, whose comparison with a tolerance ends a solve): a decomposed run
// (docs/mpi.md) adds other partial sums than the serial build does, and a float or double sum
// would then differ in its last bits, and with it, rarely, an iteration count.
//
// Terms are non-negative (errors, compressions). A term's bits below 2^-64 are dropped (2^-64 is
// 1e-19 of a unit: far below a float's resolution of any error a solver compares); a term at or
// above 2^40, or not a number, counts in `overflow`, and value() is then NaN, as a float
// sum would have turned into infinity or NaN.
#include <cmath>
#include <cstdint>
#include <limits>

namespace sph {

// (GCC's and Clang's 128-bit integers; __extension__ tells -Wpedantic they are meant)
__extension__ typedef __int128 Int128;
__extension__ typedef unsigned __int128 UInt128;

struct ExactSum {
  Int128 fixed = 0;            ///< the sum, in units of 2^-64
  std::uint64_t overflow = 0;  ///< terms that were not finite numbers in [0, 2^40)

  /// One term x >= 0 (a negative term counts as overflow: the sum is for non-negative terms).
  static ExactSum of(double x) {
    ExactSum s;
    if (x >= 0 && x < 0x1p40) {
      // trunc(x 2^64) = whole(x) 2^64 + trunc(frac(x) 2^64), each step exact (x - whole(x) is,
      // and so is a product by a power of two): two conversions the processor does, not
      // libgcc's double -> 128-bit one (4 % of a DFSPH step's time went there)
      const auto whole = static_cast<std::uint64_t>(x);
      const auto frac = static_cast<std::uint64_t>((x - static_cast<double>(whole)) * 0x1p64);
      s.fixed = (static_cast<Int128>(whole) << 64) + static_cast<Int128>(frac);
    } else {
      s.overflow = 1;
    }
    return s;
  }
  ExactSum& operator+=(const ExactSum& o) {
    fixed += o.fixed;
    overflow += o.overflow;
    return *this;
  }
  /// The sum as a double (rounded once), NaN if any term overflowed.
  double value() const {
    if (overflow > 0) return std::numeric_limits<double>::quiet_NaN();
    return std::ldexp(static_cast<double>(fixed), -64);
  }
};

}  // namespace sph
