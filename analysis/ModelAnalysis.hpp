#pragma once
// Everything the fit, invert and report commands compute for one model, from the store only.
#include <optional>
#include <string>
#include <vector>

#include "analysis/CriticalPoint.hpp"
#include "analysis/DirectComparison.hpp"
#include "analysis/EnergyBalance.hpp"
#include "analysis/Inversion.hpp"
#include "analysis/PaperValues.hpp"
#include "analysis/StatePoint.hpp"
#include "store/ResultReader.hpp"

namespace jamsweep::analysis {

struct AnalysisOptions {
    std::string campaign;              // empty: every campaign in the database
    std::string law;                   // empty: every contact law the results hold
    std::vector<double> pressures;     // Pi* for the inversion; empty: the paper's for the law
    double i_min = 1e-3, i_max = 1e-1; // the window of the direct phi fit (the paper's Fig. 1)
    CriticalPointOptions critical;
    bool invert = true; // false: skip the inversion (fit needs none)
};

struct ModelAnalysis {
    ModelTable table;
    PaperValues paper;
    CriticalPoint critical;
    // The same fits over two-decade windows starting at each measured Gamma (those holding at
    // least three Gamma values), slowest first: how nu_c and the exponents move as the window
    // goes towards Gamma -> 0, where the paper's exponents are defined.
    std::vector<CriticalPoint> windows;
    EnergyBalance energy;
    std::vector<double> pressures;
    std::vector<InversionPoint> inversion;  // every Gamma for every Pi*, in that order
    std::vector<FrictionFit> friction_fits; // one per Pi*
    std::vector<DirectComparison> direct;   // the constant-pressure runs against the inversion
    // State points whose Sigma or Pi relative error exceeds the reproduction target (3%).
    std::vector<const StatePoint*> imprecise(double limit = 0.03) const;
};

// Analyses each model the records hold (one per (law, n, eta, dt)); `source` names where they came
// from in messages. Throws Error(InvalidInput) when there is nothing to analyse, or a bad option.
std::vector<ModelAnalysis> analyse(const std::vector<ResultRecord>& records,
                                   const AnalysisOptions& options, const std::string& source);

void validate(const AnalysisOptions& options);

// A short, file-name-safe name for the model: its law when that is unique in `all`, else the law
// with n, eta and dt.
std::string modelSlug(const ModelKey& model, const std::vector<ModelAnalysis>& all);

} // namespace jamsweep::analysis
