#pragma once
// The rows `jamsweep query` prints: the results view's 25 columns docs/schema.md lists, in that
// order, selected by campaign, law and nu and Gamma bounds, then task_hash (the same task in two
// copies of a database). The SQL on the view stays in store/.
#include <optional>
#include <string>

#include "store/ResultStore.hpp"

namespace jamsweep {

struct ResultFilter {
    std::string campaign, law; // empty: any
    // Inclusive bounds, compared as given (the caller widens them for printed values).
    std::optional<double> nu_min, nu_max, gamma_min, gamma_max;
};

// Ordered by campaign, law, nu, Gamma and seed. The last column, task_hash, is not one of the 25.
sql::Statement selectResults(ResultStore& store, const ResultFilter& filter);

} // namespace jamsweep
