#pragma once
// The contact law of a run: one of three small value types, chosen once per run. The pair loop is
// instantiated for each law, so the choice is never made per pair.
#include <string>
#include <string_view>
#include <variant>

#include "engine/Error.hpp"
#include "engine/HertzRelativeSpringDashpot.hpp"
#include "engine/HertzSpringDashpot.hpp"
#include "engine/LinearSpringDashpot.hpp"

namespace jamsweep {

enum class ContactLawKind { Linear, Hertz, HertzRelative };

using ContactLaw =
    std::variant<LinearSpringDashpot, HertzSpringDashpot, HertzRelativeSpringDashpot>;

inline std::string_view lawName(ContactLawKind kind) {
    switch (kind) {
    case ContactLawKind::Linear:
        return "linear";
    case ContactLawKind::Hertz:
        return "hertz";
    case ContactLawKind::HertzRelative:
        return "hertz-relative";
    }
    return "?";
}

inline ContactLawKind parseLaw(std::string_view name) {
    if (name == "linear") return ContactLawKind::Linear;
    if (name == "hertz") return ContactLawKind::Hertz;
    if (name == "hertz-relative") return ContactLawKind::HertzRelative;
    throwInvalid("law: unknown contact law '" + std::string(name) +
                 "' (expected linear, hertz or hertz-relative)");
}

// Stiffness is the unit of force in every law (k = k'' = k' = 1); eta is the damping input.
inline ContactLaw makeContactLaw(ContactLawKind kind, double eta) {
    switch (kind) {
    case ContactLawKind::Linear:
        return LinearSpringDashpot({1.0, eta});
    case ContactLawKind::Hertz:
        return HertzSpringDashpot({1.0, eta});
    case ContactLawKind::HertzRelative:
        return HertzRelativeSpringDashpot({1.0, eta});
    }
    throw Error(ErrorCode::Internal, "bad contact law kind");
}

} // namespace jamsweep
