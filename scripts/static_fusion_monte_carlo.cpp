// Monte Carlo behind tests/integration/accuracy/test_static_fusion.cpp's bias-instability
// window: the generator's accel-x error model (sim/sensor_model.cpp, thesis Tables 2.9/2.11 at
// 200 Hz, common-mode share s of the white noise and of the Markov drift; x is the axis where
// chip 2 is not opposed, so fused = (chip1 + chip2)/2 keeps the common share), one-hour records,
// bias instability = min overlapping Allan deviation / 0.664 over tau <= T/div, as the test does.
// Prints how many hours have the fused figure below both chips' and the mean fused/chip ratio.
//
//   g++ -O2 -o /tmp/static_fusion_mc scripts/static_fusion_monte_carlo.cpp
//   /tmp/static_fusion_mc HOURS SHARE DIV      (e.g. 100 0.4 9, then 60 0.4 50)
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <random>
#include <vector>

static double bias_instability(const std::vector<double>& y, std::size_t div) {
  const std::size_t n = y.size();
  double mean = 0;
  for (double v : y) mean += v;
  mean /= static_cast<double>(n);
  std::vector<double> c(n + 1, 0);
  for (std::size_t i = 0; i < n; ++i) c[i + 1] = c[i] + y[i] - mean;
  double best = 1e300;
  for (std::size_t m = 1; m <= n / div; m *= 2) {
    double sum = 0;
    std::size_t terms = 0;
    for (std::size_t k = 0; k + 2 * m <= n; ++k) {
      const double d = (c[k + 2 * m] - 2 * c[k + m] + c[k]) / static_cast<double>(m);
      sum += d * d;
      ++terms;
    }
    best = std::min(best, std::sqrt(0.5 * sum / static_cast<double>(terms)));
  }
  return best / 0.664;
}

int main(int argc, char** argv) {
  const int hours = argc > 1 ? std::atoi(argv[1]) : 100;
  const double s = argc > 2 ? std::atof(argv[2]) : 0.4;
  const std::size_t div = argc > 3 ? static_cast<std::size_t>(std::atoi(argv[3])) : 9;
  const double phi_ref = 0.9987, sigma2_ref = 7.8813e-7, white_var = 0.0357;  // accel x
  const double q = sigma2_ref / (1 - phi_ref * phi_ref);                      // stationary variance
  const double phi = std::pow(phi_ref, 100.0 / 200.0);  // 100 Hz reference -> 200 Hz
  const double drive = std::sqrt(q * (1 - phi * phi));
  const std::size_t n = 720000;
  int below_both = 0;
  double ratio1 = 0, ratio2 = 0;
  for (int h = 0; h < hours; ++h) {
    std::mt19937_64 g(static_cast<unsigned>(h + 1));
    std::normal_distribution<double> N(0, 1);
    double mc = std::sqrt(s * q) * N(g), m1 = std::sqrt((1 - s) * q) * N(g),
           m2 = std::sqrt((1 - s) * q) * N(g);
    std::vector<double> a(n), b(n), f(n);
    for (std::size_t i = 0; i < n; ++i) {
      mc = phi * mc + std::sqrt(s) * drive * N(g);
      m1 = phi * m1 + std::sqrt(1 - s) * drive * N(g);
      m2 = phi * m2 + std::sqrt(1 - s) * drive * N(g);
      const double wc = std::sqrt(s * white_var) * N(g);
      a[i] = mc + m1 + wc + std::sqrt((1 - s) * white_var) * N(g);
      b[i] = mc + m2 + wc + std::sqrt((1 - s) * white_var) * N(g);
      f[i] = 0.5 * (a[i] + b[i]);
    }
    const double bf = bias_instability(f, div), b1 = bias_instability(a, div),
                 b2 = bias_instability(b, div);
    below_both += bf < std::min(b1, b2);
    ratio1 += bf / b1;
    ratio2 += bf / b2;
  }
  std::printf(
      "share %.2f, tau <= T/%zu: fused below both chips in %d of %d hours; mean ratio "
      "fused/chip1 %.3f, fused/chip2 %.3f\n",
      s, div, below_both, hours, ratio1 / hours, ratio2 / hours);
}
