#include "delam/fvk/airy.hpp"

#include <fftw3.h>

#include <cmath>
#include <complex>
#include <memory>

#include "delam/common/error.hpp"

namespace delam::fvk {

namespace {

constexpr double kPi = 3.14159265358979323846;

struct FftwFree {
  void operator()(void* p) const { fftw_free(p); }
};
using ComplexBuffer = std::unique_ptr<fftw_complex[], FftwFree>;

ComplexBuffer complex_buffer(std::size_t n) {
  auto* p = static_cast<fftw_complex*>(fftw_malloc(sizeof(fftw_complex) * n));
  if (!p) throw Error("fvk: out of memory for an FFT buffer");
  return ComplexBuffer(p);
}

void check_grid(const PeriodicGrid& g, std::size_t values) {
  if (g.n < 4 || g.n % 2 != 0)
    throw Error("fvk: the periodic grid needs an even number of points >= 4");
  if (!(g.extent_nm > 0)) throw Error("fvk: the periodic grid needs a positive extent");
  if (values != g.size()) throw Error("fvk: field size does not match the grid");
}

// The spectrum of a real field on the grid: n rows (ky) x (n/2 + 1) columns (kx), FFTW's r2c
// layout, unnormalized.
struct Spectrum {
  int n = 0;
  int half = 0;
  ComplexBuffer c;
  std::size_t size() const { return static_cast<std::size_t>(n) * static_cast<std::size_t>(half); }
};

Spectrum forward(const PeriodicGrid& g, std::span<const double> f) {
  Spectrum s;
  s.n = g.n;
  s.half = g.n / 2 + 1;
  s.c = complex_buffer(s.size());
  // An out-of-place r2c transform preserves its input, and FFTW_ESTIMATE does not write to the
  // arrays while planning, so the caller's array is used as it is (FFTW checks its alignment).
  auto* in = const_cast<double*>(f.data());
  fftw_plan plan =
      fftw_plan_dft_r2c_2d(g.n, g.n, in, s.c.get(), FFTW_ESTIMATE | FFTW_PRESERVE_INPUT);
  if (!plan) throw Error("fvk: FFTW could not plan the forward transform");
  fftw_execute(plan);
  fftw_destroy_plan(plan);
  return s;
}

// Wavenumbers (rad/nm) of column i and row j; `odd_ok` is false on a Nyquist line, where a
// first derivative of a real field has no representable value and is set to zero.
struct Wavenumber {
  double k;
  bool odd_ok;
};
Wavenumber kx_of(const PeriodicGrid& g, int i) { return {2 * kPi * i / g.extent_nm, i != g.n / 2}; }
Wavenumber ky_of(const PeriodicGrid& g, int j) {
  const int m = j <= g.n / 2 ? j : j - g.n;
  return {2 * kPi * m / g.extent_nm, j != g.n / 2};
}

// Inverse transform of multiplier(kx, ky) * spectrum, normalized; the spectrum is untouched.
template <class Multiplier>
std::vector<double> inverse(const PeriodicGrid& g, const Spectrum& s, Multiplier m) {
  ComplexBuffer work = complex_buffer(s.size());
  std::vector<double> out(g.size());
  fftw_plan plan = fftw_plan_dft_c2r_2d(g.n, g.n, work.get(), out.data(), FFTW_ESTIMATE);
  if (!plan) throw Error("fvk: FFTW could not plan the inverse transform");
  const double norm = 1.0 / static_cast<double>(g.size());
  for (int j = 0; j < g.n; ++j) {
    const Wavenumber ky = ky_of(g, j);
    for (int i = 0; i < s.half; ++i) {
      const Wavenumber kx = kx_of(g, i);
      const std::size_t k = static_cast<std::size_t>(j) * s.half + i;
      const std::complex<double> v = m(kx, ky) * std::complex<double>(s.c[k][0], s.c[k][1]) * norm;
      work[k][0] = v.real();
      work[k][1] = v.imag();
    }
  }
  fftw_execute(plan);
  fftw_destroy_plan(plan);
  return out;
}

}  // namespace

std::vector<double> solve_polyharmonic(const PeriodicGrid& g, std::span<const double> f,
                                       int power) {
  check_grid(g, f.size());
  if (power < 1) throw Error("fvk: solve_polyharmonic needs power >= 1");
  const Spectrum s = forward(g, f);
  return inverse(g, s, [power](Wavenumber kx, Wavenumber ky) {
    const double k2 = kx.k * kx.k + ky.k * ky.k;
    if (k2 == 0) return 0.0;
    // (grad^2)^p -> (-k^2)^p.
    return 1.0 / std::pow(-k2, power);
  });
}

AiryStress solve_airy(const PeriodicGrid& g, std::span<const double> kg, double youngs,
                      Compatibility eq, bool components) {
  check_grid(g, kg.size());
  AiryStress out;
  std::vector<double> source(kg.size());
  double mean = 0;
  for (std::size_t k = 0; k < kg.size(); ++k) {
    source[k] = -youngs * kg[k];
    mean += source[k];
  }
  out.source_mean = mean / static_cast<double>(kg.size());
  const int power = eq == Compatibility::biharmonic ? 2 : 1;
  const Spectrum s = forward(g, source);
  auto chi_hat = [power](Wavenumber kx, Wavenumber ky) {
    const double k2 = kx.k * kx.k + ky.k * ky.k;
    return k2 == 0 ? 0.0 : 1.0 / std::pow(-k2, power);
  };
  // d_x d_x -> -kx^2, d_x d_y -> -kx ky.
  out.trace = inverse(g, s, [&](Wavenumber kx, Wavenumber ky) {
    return -(kx.k * kx.k + ky.k * ky.k) * chi_hat(kx, ky);
  });
  if (components) {
    out.chi = inverse(g, s, chi_hat);
    out.sxx =
        inverse(g, s, [&](Wavenumber kx, Wavenumber ky) { return -ky.k * ky.k * chi_hat(kx, ky); });
    out.syy =
        inverse(g, s, [&](Wavenumber kx, Wavenumber ky) { return -kx.k * kx.k * chi_hat(kx, ky); });
    // sigma_xy = -chi_xy -> +kx ky chi_hat.
    out.sxy = inverse(g, s, [&](Wavenumber kx, Wavenumber ky) {
      return (kx.odd_ok && ky.odd_ok) ? kx.k * ky.k * chi_hat(kx, ky) : 0.0;
    });
  }
  return out;
}

std::vector<std::vector<double>> stress_divergence(const PeriodicGrid& g,
                                                   std::span<const double> sxx,
                                                   std::span<const double> syy,
                                                   std::span<const double> sxy) {
  check_grid(g, sxx.size());
  check_grid(g, syy.size());
  check_grid(g, sxy.size());
  const std::complex<double> I(0, 1);
  auto dx = [&](Wavenumber kx, Wavenumber) {
    return kx.odd_ok ? I * kx.k : std::complex<double>(0);
  };
  auto dy = [&](Wavenumber, Wavenumber ky) {
    return ky.odd_ok ? I * ky.k : std::complex<double>(0);
  };
  const Spectrum a = forward(g, sxx), b = forward(g, syy), c = forward(g, sxy);
  std::vector<double> dxx = inverse(g, a, dx), dyxy = inverse(g, c, dy);
  std::vector<double> dxxy = inverse(g, c, dx), dyyy = inverse(g, b, dy);
  for (std::size_t k = 0; k < dxx.size(); ++k) {
    dxx[k] += dyxy[k];
    dxxy[k] += dyyy[k];
  }
  return {dxx, dxxy};
}

}  // namespace delam::fvk
