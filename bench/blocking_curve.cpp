// The statistics behind one run's error bar: the production time series of Sigma and Pi at one
// state point, their blocking curves (standard error against block length, with the level the
// engine's estimator picks) and their normalised autocorrelation functions. This is how to see
// why an error bar is what it is, and whether the series still correlates beyond the chosen
// block (bench/error_calibration.py measures whether the bars are honest across seeds).
//   blocking_curve [--nu 0.64] [--gamma 1e-3] [--n 1728] [--seed 1] [--equil-strain 2]
//                  [--prod-strain 10]
//   blocking_curve --run-file FILE.h5   the same for a finished task of a campaign, from its run
//                  file: the production samples, and the engine's error from its checkpoint's
//                  blocking levels (so exactly the error the database holds)
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <type_traits>
#include <variant>
#include <vector>

#include "engine/Simulation.hpp"
#include "store/RunFile.hpp"

namespace {

void report(const char* name, const std::vector<double>& x, double strain_per_sample,
            const jamsweep::Estimate& engine) {
    const std::size_t n = x.size();
    double mean = 0.0;
    for (double v : x)
        mean += v;
    mean /= static_cast<double>(n);
    double var = 0.0;
    for (double v : x)
        var += (v - mean) * (v - mean);
    var /= static_cast<double>(n - 1);
    std::printf("%s: %zu samples, one per %.4g strain; mean %.6g, engine error %.3g "
                "(N_eff %.1f, %s)\n",
                name, n, strain_per_sample, mean, engine.error, engine.effective_samples,
                engine.converged ? "converged" : "not converged: a bound");
    // Means of ten equal stretches of production: a drift left from the start shows here.
    // Means over each unit of strain: the scale of the slow fluctuations.
    if (n * strain_per_sample >= 2.0) {
        std::printf("  means of each unit of strain:");
        const std::size_t per_unit =
            static_cast<std::size_t>(std::llround(1.0 / strain_per_sample));
        for (std::size_t lo = 0; lo + per_unit <= n; lo += per_unit) {
            double m = 0.0;
            for (std::size_t i = lo; i < lo + per_unit; ++i)
                m += x[i];
            std::printf(" %.4g", m / static_cast<double>(per_unit));
        }
        std::printf("\n");
    }
    std::printf("  means of ten stretches, relative to the mean:");
    for (int q = 0; q < 10; ++q) {
        double m = 0.0;
        const std::size_t lo = n * q / 10, hi = n * (q + 1) / 10;
        for (std::size_t i = lo; i < hi; ++i)
            m += x[i];
        std::printf(" %+.3f", m / static_cast<double>(hi - lo) / mean - 1.0);
    }
    std::printf("\n  blocking: block strain, blocks, standard error, error / engine error\n");
    std::vector<double> b = x;
    for (double block = strain_per_sample; b.size() >= 4; block *= 2) {
        double m = 0.0;
        for (double v : b)
            m += v;
        m /= static_cast<double>(b.size());
        double s2 = 0.0;
        for (double v : b)
            s2 += (v - m) * (v - m);
        const double se =
            std::sqrt(s2 / static_cast<double>(b.size() - 1) / static_cast<double>(b.size()));
        std::printf("  %10.4g %8zu %12.4g %8.2f\n", block, b.size(), se, se / engine.error);
        std::vector<double> next(b.size() / 2);
        for (std::size_t i = 0; i < next.size(); ++i)
            next[i] = 0.5 * (b[2 * i] + b[2 * i + 1]);
        b.swap(next);
    }
    // Autocorrelation at lags in geometric steps, and the integrated time with Sokal's window
    // (sum up to the first lag M with M >= 5 tau(M)).
    std::printf("  autocorrelation: lag strain, C(lag)\n");
    auto acf = [&](std::size_t lag) {
        double c = 0.0;
        for (std::size_t i = 0; i + lag < n; ++i)
            c += (x[i] - mean) * (x[i + lag] - mean);
        return c / static_cast<double>(n - lag) / var;
    };
    for (std::size_t lag = 1; lag < n / 4; lag = lag < 4 ? lag + 1 : lag * 2)
        std::printf("  %10.4g %8.3f\n", lag * strain_per_sample, acf(lag));
    double tau = 0.5;
    std::size_t m = 1;
    for (; m < n / 2; ++m) {
        tau += acf(m);
        if (static_cast<double>(m) >= 5.0 * tau) break;
    }
    const double se_tau = std::sqrt(2.0 * tau * var / static_cast<double>(n));
    std::printf("  integrated autocorrelation time %.3g samples (%.3g strain, window %zu): "
                "error %.3g, %.2f x the engine's\n\n",
                tau, tau * strain_per_sample, m, se_tau, se_tau / engine.error);
}

} // namespace

// The production samples of a finished run file, and the engine's estimates from its checkpoint.
int fromRunFile(const std::string& path) {
    const jamsweep::RunFileContents f = jamsweep::RunFile::read(path);
    if (!f.checkpoint) {
        std::fprintf(stderr, "blocking_curve: %s has no checkpoint\n", path.c_str());
        return 1;
    }
    for (const auto& [name, value] : f.parameters.values) {
        std::printf("%s = ", name.c_str());
        std::visit(
            [](const auto& v) {
                if constexpr (std::is_same_v<std::decay_t<decltype(v)>, std::string>)
                    std::printf("%s\n", v.c_str());
                else
                    std::printf("%.12g\n", static_cast<double>(v));
            },
            value);
    }
    std::printf("\n");
    for (int o : {jamsweep::kSigma, jamsweep::kPi}) {
        jamsweep::BlockingAccumulator acc;
        acc.restore(f.checkpoint->stats[o]);
        const jamsweep::Estimate e = acc.estimate();
        // The engine's production samples are the last e.samples of the series.
        const std::vector<double>& all = f.series.values[o];
        if (e.samples < 16 || e.samples > all.size()) {
            std::fprintf(stderr, "blocking_curve: %s: %llu production samples of %zu\n",
                         path.c_str(), static_cast<unsigned long long>(e.samples), all.size());
            return 1;
        }
        const std::size_t first = all.size() - e.samples;
        const std::vector<double> x(all.begin() + static_cast<std::ptrdiff_t>(first), all.end());
        const std::vector<double>& g = f.series.strain;
        const double per = (g.back() - g[first]) / static_cast<double>(all.size() - 1 - first);
        report(jamsweep::kObservableNames[o].data(), x, per, e);
    }
    return 0;
}

int main(int argc, char** argv) {
    if (argc == 3 && std::string(argv[1]) == "--run-file") {
        try {
            return fromRunFile(argv[2]);
        } catch (const std::exception& e) {
            std::fprintf(stderr, "blocking_curve: %s\n", e.what());
            return 1;
        }
    }
    jamsweep::SimulationConfig c;
    c.n = 1728;
    c.nu = 0.64;
    c.shear_rate = 1e-3;
    c.equilibrate_strain = 2.0;
    c.production_strain = 10.0;
    for (int i = 1; i + 1 < argc; i += 2) {
        const std::string a = argv[i];
        const double v = std::atof(argv[i + 1]);
        if (a == "--nu")
            c.nu = v;
        else if (a == "--gamma")
            c.shear_rate = v;
        else if (a == "--n")
            c.n = static_cast<std::size_t>(v);
        else if (a == "--seed")
            c.seed = static_cast<std::uint64_t>(v);
        else if (a == "--equil-strain")
            c.equilibrate_strain = v;
        else if (a == "--prod-strain")
            c.production_strain = v;
        else {
            std::fprintf(stderr, "blocking_curve: unknown option %s\n", argv[i]);
            return 2;
        }
    }
    try {
        jamsweep::Simulation sim(c);
        std::vector<double> sigma, pi;
        std::vector<double> strain;
        const jamsweep::SimulationResult r =
            sim.run([&](const jamsweep::Sample& s, jamsweep::Phase phase) {
                if (phase != jamsweep::Phase::Production) return;
                sigma.push_back(s.values[jamsweep::kSigma]);
                pi.push_back(s.values[jamsweep::kPi]);
                strain.push_back(s.strain);
            });
        if (sigma.size() < 16) {
            std::fprintf(stderr, "blocking_curve: only %zu samples\n", sigma.size());
            return 1;
        }
        const double per =
            (strain.back() - strain.front()) / static_cast<double>(strain.size() - 1);
        report("Sigma", sigma, per, r[jamsweep::kSigma]);
        report("Pi", pi, per, r[jamsweep::kPi]);
    } catch (const std::exception& e) {
        std::fprintf(stderr, "blocking_curve: %s\n", e.what());
        return 1;
    }
    return 0;
}
