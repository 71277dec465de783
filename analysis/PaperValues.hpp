#pragma once
// The numbers of Hatano, Otsuki & Sasa, J. Phys. Soc. Jpn. 76, 023001 (2007), that the analysis
// compares against. They are the claims under test, never inputs of a fit.
#include <optional>
#include <string_view>
#include <vector>

namespace jamsweep::analysis {

struct PaperValues {
    // phi: the constant-pressure exponent of sigma/p ~ I^phi; phi_relation: the value the paper
    // gives for 2 (alpha - beta) / (2 - beta) from its alpha and beta (the two differ for Hertz,
    // where it gives no alpha or beta). energy_exponent: fitted at two nu near nu_c (Fig. 4).
    std::optional<double> alpha, beta, phi, phi_relation, energy_exponent;
    std::vector<double> pressures; // the Pi* of the paper's sigma/p-I figure for this law
    std::string_view source;
    // A later measurement of alpha at the jamming density, with its error, and where it is from.
    std::optional<double> later_alpha, later_alpha_err;
    std::string_view later_alpha_source;
};

inline PaperValues paperValues(std::string_view law) {
    PaperValues v;
    if (law == "linear") {
        // Sec. 3: alpha = 5/7, beta = 4/7; Sec. 4: phi = 1/5; Fig. 4: nu T^(3/2) ~ (Sigma
        // Gamma)^0.9; Fig. 1: Pi = 1.25e-3 and 5.4e-5.
        v.alpha = 5.0 / 7.0, v.beta = 4.0 / 7.0, v.phi = 0.2, v.phi_relation = 0.2;
        v.energy_exponent = 0.9;
        v.pressures = {1.25e-3, 5.4e-5};
        v.source = "paper Secs 3-4, Figs 1-4";
        // The first author's later stress exponent at the jamming density, 0.64(2).
        v.later_alpha = 0.64, v.later_alpha_err = 0.02;
        v.later_alpha_source = "Hatano 2008, arXiv:0804.0477";
    } else if (law == "hertz") {
        // Figs 6-8: alpha and beta "seem to change slightly" (no values given); phi "does not
        // deviate so much from 1/5"; p sqrt(a)/k'' = 6.625e-4 in Fig. 6.
        v.phi = 0.2, v.pressures = {6.625e-4}, v.source = "paper Figs 6-8";
    } else if (law == "hertz-relative") {
        // Fig. 6, data 1 and 2 (direct constant-pressure runs, N = 10800).
        v.phi = 0.2, v.pressures = {3.75e-5, 1.92e-3}, v.source = "paper Fig. 6";
    }
    return v;
}

} // namespace jamsweep::analysis
