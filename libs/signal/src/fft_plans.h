#pragma once
// FFTs kept per thread, for the signal library's transforms (private header).
//
// Eigen's FFT (kissfft) of lengths the library chooses: even 2^a 3^b 5^c (Bluestein for the
// cosine transforms of any length, dct.h; the zero-padded lag products) and the Welch
// segments. A plan (its twiddles) is made once per thread and size; the buffers stay with
// it. Deterministic: the same input gives the same bits on every run and thread.
#include <unsupported/Eigen/FFT>

#include <complex>
#include <cstddef>
#include <vector>

namespace roadfleet::fft {

enum class Transform {
  complex_forward,   ///< in place on `spectrum` (n): X_k = sum_j x_j e^(-2 pi i jk / n)
  complex_backward,  ///< in place on `spectrum` (n): x_j = sum_k X_k e^(+2 pi i jk / n), unnormalised
  real_to_complex,   ///< from `real` (n) to `spectrum` (n / 2 + 1), unnormalised
  complex_to_real,   ///< from `spectrum` (n / 2 + 1) to `real` (n), unnormalised
};

class Plan {
 public:
  Plan(Transform transform, std::size_t n);
  Plan(const Plan&) = delete;
  Plan& operator=(const Plan&) = delete;

  const Transform transform;
  const std::size_t n;
  double* real = nullptr;                    ///< n values; real_to_complex and complex_to_real only
  std::complex<double>* spectrum = nullptr;  ///< n values (complex) or n / 2 + 1 (real)
  void execute();

 private:
  Eigen::FFT<double> fft_;
  std::vector<double> real_;
  std::vector<std::complex<double>> spectrum_, out_;
};

/// The smallest even n' >= n with no prime factor above 5: kissfft's radix-2/3/4/5 lengths
/// run at about the same time per point as a power of two (measured: 2 880 points 12.9 ns,
/// 4 096 points 13.5 ns), and lie within 1.11 x of n (n >= 200) where a power of two wastes up to 2 x.
std::size_t fast_length_at_least(std::size_t n);

/// This thread's plan of `transform` for n points (n >= 1). The reference stays valid
/// through this thread's next call (two plans can be used together) and may be dropped by
/// the one after: past a bound on the plans held one is dropped per new plan.
Plan& plan_for(Transform transform, std::size_t n);

}  // namespace roadfleet::fft
