#pragma once
// A campaign file: one contact model and run length, a grid of (nu, gamma) points, or (pi, gamma)
// points at constant pressure (a product of two axes, or explicit points with their own seeds),
// and a list of seeds. campaigns/reference.toml documents every key.
// Parsing refuses a bad file as a whole, with one line naming the key, so that nothing of a
// half-valid campaign is ever run.
#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "engine/SimulationConfig.hpp"

namespace jamsweep {

// One explicit point of [grid] points: nu (pi at constant pressure), gamma and its own seeds
// (empty: the campaign's run.seeds).
struct GridPoint {
    double value = 0.0;
    double gamma = 0.0;
    std::vector<std::uint64_t> seeds;
};

struct Campaign {
    std::string name;
    std::string description;
    std::filesystem::path path; // the file (empty when parsed from text)
    std::string text;           // the file's exact text, stored in the DB
    // law, n, eta, dt (empty means the engine's default), equilibrate_strain, production_strain,
    // skin and the ensemble (with, for constant pressure, barostat_strain and nu, the initial
    // volume fraction) are filled; nu (constant volume), pi_target, shear_rate and seed are set
    // per task by expandTasks.
    SimulationConfig model_run;
    std::vector<std::uint64_t> seeds;
    double checkpoint_interval_s = 60;
    int max_attempts = 3; // attempts per task, the first one included
    // constant volume: nu x gamma; constant pressure (model_run.ensemble): pi x gamma, nu empty
    std::vector<double> nu;
    std::vector<double> pi;
    std::vector<double> gamma;
    // or explicit points instead of the product (then nu, pi and gamma are empty)
    std::vector<GridPoint> points;
};

// Empty when the name is a valid campaign name, else what is wrong with it.
std::string campaignNameProblem(std::string_view name);

// Throws Error(InvalidInput) with one line "<source_name>:<line>: <key>: <what is wrong>".
Campaign parseCampaign(std::string_view text, const std::string& source_name);
// Reads and parses the file; a missing or unreadable file is an InvalidInput error naming it.
Campaign loadCampaign(const std::filesystem::path& path);
// One config per (nu or pi, gamma, seed), nu- or pi-major, then gamma, then seed; with explicit
// points, in their order, then seed. Each passes validate().
std::vector<SimulationConfig> expandTasks(const Campaign& c);

} // namespace jamsweep
