// The files of `hesa analyze`: the Markdown report laid out like the thesis's tables (chip 1,
// chip 2, fused side by side), the plot data and the PNG plots (gnuplot, run as subprocesses).
#include "analysis/imu_report.hpp"

#include <unistd.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <functional>
#include <iterator>
#include <sstream>
#include <stdexcept>
#include <thread>

namespace hesa::analysis {

namespace fs = std::filesystem;
using analysis::kAnalysisChannelCount;
using analysis::kAnalysisChannelNames;
using analysis::kSourceNames;
using Result = analysis::DeviceCharacterisation;

std::string num(double v, int precision) {
  if (!std::isfinite(v)) return "–";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*g", precision, v);
  return buf;
}

namespace {

using Channel = analysis::ChannelCharacterisation;

std::vector<std::size_t> sources_of(const Result& r) {
  return r.has_chip2 ? std::vector<std::size_t>{0, 1, 2} : std::vector<std::size_t>{0};
}

/// | NAME | chip 1 | chip 2 | fused | for one number per channel.
void side_by_side(std::ostream& md, const Result& r, const std::string& title,
                  const std::function<std::string(const Channel&, std::size_t)>& cell) {
  md << "| " << title;
  for (auto s : sources_of(r)) md << " | " << kSourceNames[s];
  md << " |\n|---";
  for (std::size_t i = 0; i < sources_of(r).size(); ++i) md << "|---:";
  md << "|\n";
  for (std::size_t c = 0; c < kAnalysisChannelCount; ++c) {
    md << "| " << kAnalysisChannelNames[c];
    for (auto s : sources_of(r)) md << " | " << cell((*r.source[s])[c], c);
    md << " |\n";
  }
  md << "\n";
}

/// How many channels the fused device has below both chips, for a metric.
std::string fused_wins(const Result& r, const std::function<double(const Channel&)>& metric,
                       std::initializer_list<std::size_t> channels) {
  if (!r.has_chip2) return "–";
  std::size_t wins = 0;
  std::string which;
  for (std::size_t c : channels) {
    const double f = metric((*r.source[2])[c]);
    const bool win = f < metric((*r.source[0])[c]) && f < metric((*r.source[1])[c]);
    wins += win ? 1 : 0;
    if (!win) which += std::string(which.empty() ? " (not on " : ", ") + kAnalysisChannelNames[c];
  }
  if (!which.empty()) which += ")";
  return std::to_string(wins) + " of " + std::to_string(channels.size()) + which;
}

std::string slurp_text(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  if (!in) throw std::runtime_error(p.string() + ": cannot read");
  return std::string(std::istreambuf_iterator<char>(in), {});
}

}  // namespace

void write_imu_report(const fs::path& dir, const ImuReportSource& o,
                      const analysis::DeviceSeries& se, const Result& r,
                      const analysis::CharacterisationConfig& cfg,
                      const analysis::TemperatureCharacterisation* thermal, bool plots,
                      const std::vector<analysis::SuggestedParameter>& suggested) {
  std::ofstream md(dir / "report.md");
  if (!md) throw std::runtime_error((dir / "report.md").string() + ": cannot write");
  md << "# IMU characterisation: " << o.device << "\n\n"
     << "Input `" << o.input << "`, device `" << o.device << "` ("
     << (se.has_chip2 ? "2 chips" : "1 chip") << "), " << num(se.rate_hz, 6) << " Hz, "
     << se.samples << " samples over " << num(se.duration_s, 6) << " s; " << se.sequence_gaps
     << " lost samples (sequence gaps, not filled in), " << se.saturated_samples
     << " samples with a saturated channel.\n"
     << "Units: accelerometer m/s², gyroscope °/s. How to read this: docs/analyze.md.\n\n";
  if (se.has_chip2) {
    md << "## Fused against each chip\n\n| metric | fused below both chips |\n|---|---|\n"
       << "| noise variance (Tables 2.9/2.10) | "
       << fused_wins(r, [](const Channel& c) { return c.distribution.variance; },
                     {0, 1, 2, 3, 4, 5})
       << " |\n| point B, bias stability (Tables 2.5/2.6) | "
       << fused_wins(r, [](const Channel& c) { return c.allan_summary.point_b; },
                     {0, 1, 2, 3, 4, 5})
       << " |\n| Markov σ² of the drifting bias (Tables 2.11/2.12) | "
       << fused_wins(r,
                     [](const Channel& c) {
                       return c.drift.found ? c.drift.stationary_variance : INFINITY;
                     },
                     {0, 1, 2, 3, 4, 5})
       << " |\n\n";
  }
  md << "## Allan deviation (thesis 2.5.2, Tables 2.5/2.6)\n\n"
     << "Overlapping Allan deviation, " << cfg.allan.points_per_decade
     << " τ per decade. Point A: σ at one sample; slope A: before the dip; point B: the "
        "dip (first local minimum, bias stability) at τ_B; slope B: after the dip.\n\n"
     << "| NAME | point A | slope A | point B | τ_B (s) | slope B "
        "|\n|---|---:|---:|---:|---:|---:|\n";
  for (std::size_t c = 0; c < kAnalysisChannelCount; ++c) {
    for (auto s : sources_of(r)) {
      const auto& a = (*r.source[s])[c].allan_summary;
      md << "| " << kSourceNames[s] << " " << kAnalysisChannelNames[c] << " | " << num(a.point_a)
         << " | " << num(a.slope_a) << " | " << num(a.point_b) << " | " << num(a.point_b_tau_s)
         << " | " << num(a.slope_b) << " |\n";
    }
  }
  md << "\n### IEEE Std 952 noise terms\n\n"
     << "N: random walk at τ = 1 s (accel: velocity random walk, m/s/√s; gyro: angle random "
        "walk, °/√s, and °/√h = 60×); B: bias instability = point B / 0.664 (gyro also °/h); "
        "K: rate random walk (unit/√s); R: rate ramp (unit/s).\n\n"
     << "| NAME | N | N (/√h) | B | B (/h) | K | R |\n|---|---:|---:|---:|---:|---:|---:|\n";
  for (std::size_t c = 0; c < kAnalysisChannelCount; ++c) {
    for (auto s : sources_of(r)) {
      const auto& a = (*r.source[s])[c].allan_summary;
      const bool gyro = analysis::is_gyro_channel(c);
      md << "| " << kSourceNames[s] << " " << kAnalysisChannelNames[c] << " | "
         << num(a.random_walk) << " | " << num(a.random_walk * 60.0) << " | "
         << num(a.bias_instability) << " | "
         << (gyro ? num(a.bias_instability * 3600.0) : std::string("–")) << " | "
         << num(a.rate_random_walk) << " | " << num(a.rate_ramp) << " |\n";
    }
  }
  if (plots)
    md << "\n![Allan deviation, accelerometers](allan_acc.png)\n![Allan deviation, "
          "gyroscopes](allan_gyro.png)\n";
  md << "\n## Power spectral density (thesis 2.5.3, Tables 2.7/2.8)\n\n"
     << "Welch, Hann window, " << r.source[0]->at(0).psd.segment_samples << "-sample segments, "
     << "50 % overlap. PSD slope: S ∝ f^slope between "
     << num(r.source[0]->at(0).psd_summary.fit_min_hz) << " and "
     << num(r.source[0]->at(0).psd_summary.fit_max_hz) << " Hz (white: 0).\n\n";
  side_by_side(md, r, "PSD SLOPE",
               [](const Channel& c, std::size_t) { return num(c.psd_summary.slope, 3); });
  side_by_side(md, r, "noise density (unit/√Hz)",
               [](const Channel& c, std::size_t) { return num(c.psd_summary.noise_density); });
  if (plots) md << "![PSD, accelerometers](psd_acc.png)\n![PSD, gyroscopes](psd_gyro.png)\n\n";
  md << "## Noise distribution (thesis 2.5.4, Tables 2.9/2.10)\n\n";
  side_by_side(md, r, "VARIANCE",
               [](const Channel& c, std::size_t) { return num(c.distribution.variance); });
  md << "Normality: Jarque–Bera statistic (χ²₂; above 5.99 rejects a Gaussian at 5 %; it grows "
        "with N, so on hour-long logs read it with the KS distance) / binned KS distance / "
        "excess kurtosis.\n\n";
  side_by_side(md, r, "JB / KS / kurtosis", [](const Channel& c, std::size_t) {
    return num(c.distribution.jarque_bera, 3) + " / " + num(c.distribution.ks_distance, 2) + " / " +
           num(c.distribution.excess_kurtosis, 2);
  });
  if (plots) md << "![Histogram, accX](hist_acc_x.png)\n![Histogram, gyroX](hist_gyro_x.png)\n\n";
  md << "## Drifting bias (thesis 2.5.5, Tables 2.11/2.12)\n\n"
     << "Mean and linear ramp removed, moving average over "
     << num(r.source[0]->at(0).drift.window_s)
     << " s, first-order Markov b(i) = φ·b(i−1) + ε(i) from the autocorrelation. φ and σ²_bd at "
     << num(cfg.markov.reference_rate_hz) << " Hz (the rate of the thesis's tables); "
     << "at the log's rate in the second table.\n\n";
  side_by_side(md, r, "φ / σ²_bd (" + num(cfg.markov.reference_rate_hz) + " Hz)",
               [](const Channel& c, std::size_t) {
                 if (!c.drift.found) return std::string("none found");
                 return num(c.drift.phi_reference, 6) + " / " + num(c.drift.sigma2_bd_reference);
               });
  side_by_side(md, r, "T (s) / σ_b / ramp (/s)", [](const Channel& c, std::size_t) {
    return (c.drift.found ? num(c.drift.correlation_time_s, 3) + " / " +
                                num(std::sqrt(c.drift.stationary_variance), 3)
                          : std::string("– / –")) +
           " / " + num(c.drift.ramp_per_s, 3);
  });
  if (plots)
    md << "![Drift, accelerometers](drift_acc.png)\n![Drift, gyroscopes](drift_gyro.png)\n\n";
  md << "## Static bias (thesis Tables 2.3/2.4)\n\n";
  side_by_side(md, r, "MEAN", [](const Channel& c, std::size_t) { return num(c.mean, 5); });
  md << "## Temperature (thesis 2.5.1, Table 2.2)\n\n";
  if (!thermal) {
    md << "No thermal log (`--thermal FILE`: a log recorded while the device heats or cools).\n\n";
  } else {
    md << "From `" << o.thermal << "`: value = slope·T + intercept (intercept at 0 °C), "
       << "with R².\n\n| NAME | slope (/°C) | intercept | R² |\n|---|---:|---:|---:|\n";
    for (std::size_t c = 0; c < kAnalysisChannelCount; ++c) {
      for (auto s : sources_of(r)) {
        if (!thermal->source[s]) continue;
        const auto& f = (*thermal->source[s])[c];
        md << "| " << kSourceNames[s] << " " << kAnalysisChannelNames[c] << " | "
           << num(f.slope_per_c) << " | " << num(f.intercept) << " | " << num(f.r_squared, 3)
           << " |\n";
      }
    }
    md << "\n";
  }
  if (!suggested.empty()) {
    md << "## Suggested parameters (`--suggest-config`)\n\n| key | value | why |\n|---|---:|---|\n";
    for (const auto& p : suggested)
      md << "| " << p.key << " | " << num(p.value) << " | " << p.why << " |\n";
    md << "\n";
  }
  if (!md) throw std::runtime_error((dir / "report.md").string() + ": write failed");
}

// ---- plots -------------------------------------------------------------------------------

void write_imu_plot_data(const fs::path& dir, const Result& r) {
  for (auto s : sources_of(r)) {
    for (std::size_t c = 0; c < kAnalysisChannelCount; ++c) {
      const auto& ch = (*r.source[s])[c];
      const std::string stem = std::string(s == 0   ? "chip1"
                                           : s == 1 ? "chip2"
                                                    : "fused") +
                               "_" + kAnalysisChannelNames[c];
      std::ofstream a(dir / ("allan_" + stem + ".dat"));
      for (std::size_t i = 0; i < ch.allan.tau_s.size(); ++i)
        a << ch.allan.tau_s[i] << ' ' << ch.allan.deviation[i] << '\n';
      // PSD: averaged into log-spaced bands (≤ 200 points) so the plot stays readable.
      std::ofstream p(dir / ("psd_" + stem + ".dat"));
      const auto& f = ch.psd.frequency_hz;
      const auto& d = ch.psd.density;
      double band_start = f.size() > 1 ? f[1] : 1.0;
      double sum_f = 0, sum_d = 0, count = 0;
      for (std::size_t k = 1; k < f.size(); ++k) {
        sum_f += f[k];
        sum_d += d[k];
        count += 1;
        if (f[k] >= band_start * 1.05 || k + 1 == f.size()) {
          p << sum_f / count << ' ' << sum_d / count << '\n';
          sum_f = sum_d = count = 0;
          band_start = f[k];
        }
      }
      std::ofstream h(dir / ("hist_" + stem + ".dat"));
      for (std::size_t b = 0; b < ch.distribution.bin_centre.size(); ++b)
        h << ch.distribution.bin_centre[b] << ' ' << ch.distribution.density[b] << ' '
          << ch.distribution.gaussian[b] << '\n';
      std::ofstream m(dir / ("drift_" + stem + ".dat"));
      const std::size_t step = std::max<std::size_t>(1, ch.drift.average.size() / 4000);
      for (std::size_t i = 0; i < ch.drift.average.size(); i += step)
        m << ch.drift.average_time_s[i] << ' ' << ch.drift.average[i] << '\n';
    }
  }
}

bool gnuplot_available() {
  const char* path = std::getenv("PATH");
  std::stringstream ss(path ? path : "");
  std::string d;
  while (std::getline(ss, d, ':')) {
    if (!d.empty() && ::access((fs::path(d) / "gnuplot").c_str(), X_OK) == 0) return true;
  }
  return false;
}

void make_imu_plots(const fs::path& dir, const Result& r) {
  if (!gnuplot_available()) {
    throw std::runtime_error(
        "gnuplot not found on PATH: the PNG plots need it (Debian: apt-get install "
        "gnuplot-nox), or pass --no-plots for the report without plots");
  }
  const char* colour[3] = {"#1f77b4", "#d62728", "#2ca02c"};
  std::ofstream gp(dir / "plots.gp");
  gp << "set terminal pngcairo size 1000,700 noenhanced\nset grid\nset key outside right\n";
  const auto sources = sources_of(r);
  const auto plot_group = [&](const std::string& png, const std::string& kind,
                              const std::string& ylabel, bool gyro, bool x_only,
                              const std::string& setup, const std::string& cols) {
    gp << "reset\nset terminal pngcairo size 1000,700 noenhanced\nset grid\nset key outside right\n"
       << setup << "set ylabel '" << ylabel << "'\nset output '" << png << "'\nplot ";
    bool first = true;
    for (std::size_t a = 0; a < (x_only ? 1u : 3u); ++a) {
      for (auto s : sources) {
        const std::string stem = std::string(s == 0   ? "chip1"
                                             : s == 1 ? "chip2"
                                                      : "fused") +
                                 "_" + kAnalysisChannelNames[(gyro ? 3 : 0) + a];
        gp << (first ? "" : ", \\\n  ") << "'" << kind << "_" << stem << ".dat' " << cols
           << " lc rgb '" << colour[s] << "' dt " << (a + 1) << " title '" << kSourceNames[s] << " "
           << kAnalysisChannelNames[(gyro ? 3 : 0) + a] << "'";
        first = false;
      }
    }
    gp << "\n";
  };
  const std::string loglog = "set logscale xy\nset format y '%g'\n";
  plot_group("allan_acc.png", "allan", "Allan deviation (m/s^2)", false, false,
             loglog + "set xlabel 'tau (s)'\n", "using 1:2 with linespoints pt 7 ps 0.5");
  plot_group("allan_gyro.png", "allan", "Allan deviation (deg/s)", true, false,
             loglog + "set xlabel 'tau (s)'\n", "using 1:2 with linespoints pt 7 ps 0.5");
  plot_group("psd_acc.png", "psd", "PSD ((m/s^2)^2/Hz)", false, false,
             loglog + "set xlabel 'frequency (Hz)'\n", "using 1:2 with lines");
  plot_group("psd_gyro.png", "psd", "PSD ((deg/s)^2/Hz)", true, false,
             loglog + "set xlabel 'frequency (Hz)'\n", "using 1:2 with lines");
  for (const char* which : {"accX", "gyroX"}) {
    const bool gyro = which[0] == 'g';
    plot_group(std::string("hist_") + (gyro ? "gyro" : "acc") + "_x.png", "hist", "density", gyro,
               true, std::string("set xlabel '") + which + (gyro ? " (deg/s)'\n" : " (m/s^2)'\n"),
               "using 1:2 with steps");
    gp.seekp(-1, std::ios::cur);  // continue the plot command: the fitted Gaussians
    for (auto s : sources) {
      gp << ", \\\n  'hist_"
         << (s == 0   ? "chip1"
             : s == 1 ? "chip2"
                      : "fused")
         << "_" << which << ".dat' using 1:3 with lines lw 2 lc rgb '" << colour[s] << "' title '"
         << kSourceNames[s] << " Gaussian'";
    }
    gp << "\n";
  }
  plot_group("drift_acc.png", "drift", "moving average - line (m/s^2)", false, false,
             "set xlabel 'time (s)'\n", "using 1:2 with lines");
  plot_group("drift_gyro.png", "drift", "moving average - line (deg/s)", true, false,
             "set xlabel 'time (s)'\n", "using 1:2 with lines");
  gp.close();
  // Two gnuplot processes side by side (the drift plots draw most lines: the last one alone
  // takes about as long as all the others); plots.gp holds the whole script, as one run of it
  // makes the same plots. Each plot section starts with "reset" and sets everything it uses.
  const std::string script = slurp_text(dir / "plots.gp");
  const std::size_t split = script.rfind("reset\n");
  const std::array<std::string, 2> parts = {script.substr(0, split), script.substr(split)};
  { std::ofstream(dir / "plots.log", std::ios::trunc); }
  std::signal(SIGPIPE, SIG_IGN);  // a gnuplot that stops reading fails its write, not hesa
  std::array<int, 2> rc{};
  {
    std::vector<std::jthread> pool;
    for (std::size_t i = 0; i < parts.size(); ++i) {
      pool.emplace_back([&, i] {
        const std::string cmd = "cd '" + dir.string() + "' && gnuplot 2>> plots.log";
        std::FILE* pipe = ::popen(cmd.c_str(), "w");
        if (pipe == nullptr) {
          rc[i] = -1;
          return;
        }
        const bool written =
            std::fwrite(parts[i].data(), 1, parts[i].size(), pipe) == parts[i].size();
        rc[i] = ::pclose(pipe);
        if (!written && rc[i] == 0) rc[i] = -1;
      });
    }
  }  // joined
  for (int code : rc) {
    if (code != 0) {
      throw std::runtime_error("gnuplot failed (exit " + std::to_string(code) + "); see " +
                               (dir / "plots.log").string() + " and " +
                               (dir / "plots.gp").string());
    }
  }
}

}  // namespace hesa::analysis
