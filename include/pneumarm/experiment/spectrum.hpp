#pragma once
// The discrete Fourier transform of a sampled signal, and the share of a signal's
// power above a frequency (the chattering measure of metrics.hpp).

#include <complex>
#include <vector>

namespace pneumarm::experiment {

// X_k = sum_n x_n exp(-2 pi i k n / N) for k = 0..N-1, any N, by FFTW (O(N log N) for
// every length, prime ones included); thread-safe
std::vector<std::complex<double>> Dft(const std::vector<std::complex<double>>& x);

// share in [0, 1] of the power of x - mean(x) at frequencies strictly above
// `cutoff_hz`, for x sampled at `sample_rate_hz`: sum |X_k|^2 over the bins with
// min(k, N - k) * sample_rate_hz / N > cutoff_hz, divided by sum |X_k|^2; 0 when x
// is constant or has fewer than 2 samples
double PowerShareAbove(const std::vector<double>& x, double sample_rate_hz, double cutoff_hz);

}  // namespace pneumarm::experiment
