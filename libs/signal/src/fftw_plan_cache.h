#pragma once
// FFTW plans kept per thread, for the signal library's transforms (private header).
//
// Planning costs 1-20 ms for a size with large prime factors, far more than executing
// (0.05-0.7 ms at 2000-6000 points), so plans are made once per thread and size. They
// are made with FFTW_ESTIMATE, which chooses the algorithm from the size alone: the same
// input gives the same bits in every run and on every thread (FFTW_MEASURE times
// candidates and could choose differently). FFTW's planner is not thread-safe, its
// execution is: plans are made and destroyed under one lock and executed without it.
#include <fftw3.h>

#include <complex>
#include <cstddef>

namespace roadfleet::fftw {

enum class Transform {
  dct2,             ///< FFTW_REDFT10, in place on `real`: Y_k = 2 sum_j x_j cos(pi k (j + 1/2) / n)
  dct3,             ///< FFTW_REDFT01, in place on `real`: x_j = Y_0 + 2 sum_(k>0) Y_k cos(pi k (j + 1/2) / n)
  real_to_complex,  ///< r2c from `real` (n) to `spectrum` (n / 2 + 1), unnormalised
  complex_to_real,  ///< c2r from `spectrum` (n / 2 + 1, overwritten) to `real` (n), unnormalised
};

struct Plan {
  Transform transform;
  std::size_t n;
  double* real = nullptr;                  ///< n values (fftw_malloc'd)
  std::complex<double>* spectrum = nullptr;  ///< n / 2 + 1 values, real_to_complex and complex_to_real only
  fftw_plan plan = nullptr;
  void execute() const { fftw_execute(plan); }
};

/// This thread's plan of `transform` for n points (n >= 1). The reference stays valid
/// through this thread's next call (two plans can be used together) and may be dropped by
/// the one after: past a bound on the number of plans one is dropped per new plan.
const Plan& plan_for(Transform transform, std::size_t n);

}  // namespace roadfleet::fftw
