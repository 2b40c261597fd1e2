#pragma once
// FFTW plans kept per thread, for the signal library's transforms (private header).
//
// Planning costs 1-20 ms for a size with large prime factors (a REDFT10 of ~2 700
// points: 7.7 ms, against 0.09 ms to execute it), 0.04 ms for a power of two: so the
// library transforms sizes of its own choosing (powers of two, 2^a 3^b 5^c), and plans
// are made once per thread and size. They are made with FFTW_ESTIMATE, which chooses the
// algorithm from the size alone: the same input gives the same bits in every run and on
// every thread (FFTW_MEASURE times candidates and could choose differently). FFTW's planner is not thread-safe, its
// execution is: plans are made and destroyed under one lock and executed without it.
#include <fftw3.h>

#include <complex>
#include <cstddef>

namespace roadfleet::fftw {

enum class Transform {
  complex_forward,   ///< in place on `spectrum` (n): X_k = sum_j x_j e^(-2 pi i jk / n)
  complex_backward,  ///< in place on `spectrum` (n): x_j = sum_k X_k e^(+2 pi i jk / n), unnormalised
  real_to_complex,   ///< r2c from `real` (n) to `spectrum` (n / 2 + 1), unnormalised
  complex_to_real,   ///< c2r from `spectrum` (n / 2 + 1, overwritten) to `real` (n), unnormalised
};

struct Plan {
  Transform transform;
  std::size_t n;
  double* real = nullptr;                    ///< n values; real_to_complex and complex_to_real only
  std::complex<double>* spectrum = nullptr;  ///< n values (complex) or n / 2 + 1 (r2c, c2r)
  fftw_plan plan = nullptr;
  void execute() const { fftw_execute(plan); }
};

/// This thread's plan of `transform` for n points (n >= 1). The reference stays valid
/// through this thread's next call (two plans can be used together) and may be dropped by
/// the one after: past a bound on the number of plans one is dropped per new plan.
const Plan& plan_for(Transform transform, std::size_t n);

}  // namespace roadfleet::fftw
