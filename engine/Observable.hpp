#pragma once
// The observables a run measures, by index, and one sample of them: what the results, the run
// files and the statistics share, without the pair loop that computes them (Observables.hpp).
#include <array>
#include <cstdint>
#include <optional>
#include <string_view>

namespace jamsweep {

enum Observable : int {
    kSigma,
    kPi,
    kPressure,
    kN1,
    kN2,
    kTemperature,
    kCoordination,
    kDissipation,
    kElasticEnergy, // per particle [k a^2]
    kObservableCount
};

inline constexpr std::array<std::string_view, kObservableCount> kObservableNames = {
    "sigma",        "pi",          "pressure",      "n1", "n2", "temperature",
    "coordination", "dissipation", "elastic_energy"};

struct Sample {
    std::uint64_t step = 0;
    double strain = 0.0; // gamma t since the start of shear
    std::array<double, kObservableCount> values{};
    std::optional<double> nu; // volume fraction, measured at constant pressure only
};

} // namespace jamsweep
