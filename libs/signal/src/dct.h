#pragma once
// The cosine transforms of the band pass, for any length (private header).
//
// In FFTW's conventions (REDFT10 and REDFT01), for n points:
//   dct2:  Y_k = 2 sum_j x_j cos(pi k (2j + 1) / 2n)
//   dct3:  x_j = Y_0 + 2 sum_(k>0) Y_k cos(pi k (2j + 1) / 2n)     (dct3(dct2(x)) = 2n x)
// Each is the DFT of a real sequence of n points (Makhoul 1980: the even samples then the
// odd ones reversed, and a quarter-sample twiddle), for even n as one complex DFT of n / 2
// points (even and odd samples packed as real and imaginary parts), that DFT by
// Bluestein's chirp-z identity on FFTs of 2^a 3^b 5^c points (fft_plans.h), X_k = w*_k sum_j (x_j w*_j) w_(k-j),
// w_t = e^(i pi t^2 / m): profile lengths change with every pass, and a length with a
// large prime factor is slow to transform directly (kissfft: O(n p); FFTW: ~8 ms to plan
// against ~0.1 ms to run, docs/decisions.md D35).
#include <span>

namespace roadfleet::dct {

/// y = dct2(x); x and y of the same size n >= 1 (may alias).
void dct2(std::span<const double> x, std::span<double> y);

/// x = dct3(y); y and x of the same size n >= 1 (may alias).
void dct3(std::span<const double> y, std::span<double> x);

}  // namespace roadfleet::dct
