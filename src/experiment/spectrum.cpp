#include "pneumarm/experiment/spectrum.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <numeric>
#include <stdexcept>

namespace pneumarm::experiment {
namespace {

using Complex = std::complex<double>;

constexpr double kPi = 3.14159265358979323846;

bool IsPowerOfTwo(std::size_t n) { return n != 0 && (n & (n - 1)) == 0; }

// in-place iterative radix-2 FFT; a.size() must be a power of two; `sign` is -1 for
// the forward transform, +1 for the unnormalised inverse
void Radix2(std::vector<Complex>& a, double sign) {
  const std::size_t n = a.size();
  // bit-reversal permutation
  for (std::size_t i = 1, j = 0; i < n; ++i) {
    std::size_t bit = n >> 1;
    for (; j & bit; bit >>= 1) j ^= bit;
    j ^= bit;
    if (i < j) std::swap(a[i], a[j]);
  }
  for (std::size_t len = 2; len <= n; len <<= 1) {
    const double angle = sign * 2.0 * kPi / static_cast<double>(len);
    const std::size_t half = len / 2;
    for (std::size_t k = 0; k < half; ++k) {
      // twiddles computed directly (not by recurrence) to keep rounding at O(eps)
      const Complex w = std::polar(1.0, angle * static_cast<double>(k));
      for (std::size_t start = 0; start < n; start += len) {
        const Complex even = a[start + k];
        const Complex odd = a[start + k + half] * w;
        a[start + k] = even + odd;
        a[start + k + half] = even - odd;
      }
    }
  }
}

// Bluestein: with k n = (k^2 + n^2 - (k - n)^2) / 2, the DFT becomes a convolution
// of x_n w_n (w_n = exp(-i pi n^2 / N)) with conj(w), evaluated by radix-2 FFTs
std::vector<Complex> Bluestein(const std::vector<Complex>& x) {
  const std::size_t n = x.size();
  std::size_t m = 1;
  while (m < 2 * n - 1) m <<= 1;
  std::vector<Complex> chirp(n);
  for (std::size_t k = 0; k < n; ++k) {
    // k^2 mod 2N keeps the angle small and exact for long signals
    const std::size_t k2 = (k * k) % (2 * n);
    chirp[k] = std::polar(1.0, -kPi * static_cast<double>(k2) / static_cast<double>(n));
  }
  std::vector<Complex> a(m, Complex(0.0, 0.0));
  std::vector<Complex> b(m, Complex(0.0, 0.0));
  for (std::size_t k = 0; k < n; ++k) a[k] = x[k] * chirp[k];
  b[0] = std::conj(chirp[0]);
  for (std::size_t k = 1; k < n; ++k) b[k] = b[m - k] = std::conj(chirp[k]);
  Radix2(a, -1.0);
  Radix2(b, -1.0);
  for (std::size_t k = 0; k < m; ++k) a[k] *= b[k];
  Radix2(a, +1.0);
  std::vector<Complex> out(n);
  const double scale = 1.0 / static_cast<double>(m);
  for (std::size_t k = 0; k < n; ++k) out[k] = a[k] * scale * chirp[k];
  return out;
}

}  // namespace

std::vector<Complex> Dft(const std::vector<Complex>& x) {
  if (x.size() <= 1) return x;
  if (IsPowerOfTwo(x.size())) {
    std::vector<Complex> a = x;
    Radix2(a, -1.0);
    return a;
  }
  return Bluestein(x);
}

double PowerShareAbove(const std::vector<double>& x, double sample_rate_hz, double cutoff_hz) {
  if (!(sample_rate_hz > 0.0) || !std::isfinite(sample_rate_hz) || !(cutoff_hz >= 0.0)) {
    throw std::invalid_argument("PowerShareAbove: sample rate must be > 0, cutoff >= 0");
  }
  const std::size_t n = x.size();
  if (n < 2) return 0.0;
  // a constant signal has no power at all (its centred samples may carry rounding)
  bool constant = true;
  for (double v : x) constant = constant && v == x[0];
  if (constant) return 0.0;
  const double mean = std::accumulate(x.begin(), x.end(), 0.0) / static_cast<double>(n);
  std::vector<Complex> centred(n);
  for (std::size_t i = 0; i < n; ++i) centred[i] = Complex(x[i] - mean, 0.0);
  const std::vector<Complex> spectrum = Dft(centred);
  double total = 0.0;
  double above = 0.0;
  const double bin_hz = sample_rate_hz / static_cast<double>(n);
  for (std::size_t k = 0; k < n; ++k) {
    const double power = std::norm(spectrum[k]);
    total += power;
    if (static_cast<double>(std::min(k, n - k)) * bin_hz > cutoff_hz) above += power;
  }
  return total > 0.0 ? above / total : 0.0;
}

}  // namespace pneumarm::experiment
