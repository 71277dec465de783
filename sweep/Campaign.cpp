#include "sweep/Campaign.hpp"

#include <toml++/toml.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <map>
#include <system_error>
#include <tuple>

#include "engine/Error.hpp"
#include "sweep/TaskIdentity.hpp"

namespace jamsweep {

namespace {

// Guards against a typo (step = 1e-9) that would silently queue millions of runs.
constexpr std::size_t kMaxAxisValues = 10'000;
constexpr std::size_t kMaxTasks = 1'000'000;
constexpr std::size_t kMaxNameLength = 64;
constexpr std::int64_t kMaxAttempts = 1000;
// Range ends count as reached within this relative tolerance, so that 0.62..0.66 in steps of
// 0.01 includes 0.66 although 0.62 + 4 * 0.01 is not exactly 0.66 in binary.
constexpr double kRangeTolerance = 1e-9;

std::string fmt(double v) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.6g", v);
    return buf;
}

// Linear range values are rounded to 12 significant digits, so that the stored nu of
// 0.62 + 3 * 0.01 is the double nearest 0.65, as if it had been written in a list.
double roundDecimal(double v) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.12g", v);
    return std::strtod(buf, nullptr);
}

// The CLI prints messages as one line; embedded user text (a multi-line string) must not break it.
std::string oneLine(std::string s) {
    for (char& ch : s)
        if (static_cast<unsigned char>(ch) < 0x20 || ch == 0x7f) ch = ' ';
    return s;
}

std::string_view typeName(toml::node_type t) {
    switch (t) {
    case toml::node_type::table:
        return "a table";
    case toml::node_type::array:
        return "a list";
    case toml::node_type::string:
        return "a string";
    case toml::node_type::integer:
        return "an integer";
    case toml::node_type::floating_point:
        return "a floating-point number";
    case toml::node_type::boolean:
        return "a boolean";
    case toml::node_type::date:
        return "a date";
    case toml::node_type::time:
        return "a time";
    case toml::node_type::date_time:
        return "a date-time";
    case toml::node_type::none:
        break;
    }
    return "nothing";
}

std::uint32_t lineOf(const toml::node& n) {
    return n.source().begin.line;
}

std::string joined(std::initializer_list<std::string_view> words) {
    std::string out;
    std::size_t i = 0;
    for (auto w : words) {
        if (i > 0) out += (i + 1 == words.size()) ? " or " : ", ";
        out += w;
        ++i;
    }
    return out;
}

// One axis of the grid as read, with what an error about one of its values should name.
struct Axis {
    std::vector<double> values;
    std::vector<std::uint32_t> lines; // per value
    bool is_range = false;
    std::string key; // grid.nu, grid.pi or grid.gamma

    std::string keyOf(std::size_t i) const {
        return is_range ? key : key + "[" + std::to_string(i) + "]";
    }
};

class CampaignParser {
public:
    explicit CampaignParser(std::string source) : m_source(std::move(source)) {}

    Campaign parse(std::string_view text);

private:
    [[noreturn]] void fail(std::uint32_t line, const std::string& key,
                           const std::string& what) const {
        std::string message = m_source;
        if (line > 0) message += ":" + std::to_string(line);
        throwInvalid(oneLine(message + ": " + key + ": " + what));
    }
    [[noreturn]] void fail(const toml::node& at, const std::string& key,
                           const std::string& what) const {
        fail(lineOf(at), key, what);
    }

    void checkKeys(const toml::table& t, const std::string& prefix,
                   std::initializer_list<std::string_view> allowed) const;
    const toml::table* table(const toml::table& root, const std::string& key, bool required) const;
    const toml::node* required(const toml::table& t, const std::string& prefix,
                               std::string_view key) const;

    double number(const toml::node& n, const std::string& key) const;
    std::int64_t integer(const toml::node& n, const std::string& key) const;
    std::string string(const toml::node& n, const std::string& key) const;

    void readCampaign(const toml::table& t, Campaign& c);
    void readModel(const toml::table* t, Campaign& c);
    void readRun(const toml::table& t, Campaign& c);
    Axis readAxis(const toml::table& grid, std::string_view name);
    Axis readList(const toml::array& a, const std::string& key);
    Axis readLinearRange(const toml::table& t, const std::string& key);
    Axis readLogRange(const toml::table& t, const std::string& key);
    void checkAxis(const Axis& axis) const;
    std::vector<std::uint64_t> readSeeds(const toml::node& n, const std::string& key) const;
    void readPoints(const toml::node& n, Campaign& c);
    void validateGrid(const Campaign& c) const;
    void validatePoints(const Campaign& c) const;

    std::string m_source;
    // Where each key was given (or, when absent, its table), for errors found after reading.
    std::map<std::string, std::uint32_t> m_lines;
    Axis m_nu; // grid.nu, or grid.pi at constant pressure
    Axis m_gamma;
    std::vector<std::uint32_t> m_point_lines; // per grid.points entry
};

void CampaignParser::checkKeys(const toml::table& t, const std::string& prefix,
                               std::initializer_list<std::string_view> allowed) const {
    for (auto&& [k, v] : t) {
        if (std::find(allowed.begin(), allowed.end(), k.str()) != allowed.end()) continue;
        const std::string dotted =
            prefix.empty() ? std::string(k.str()) : prefix + "." + std::string(k.str());
        const std::uint32_t line = k.source().begin.line ? k.source().begin.line : lineOf(v);
        fail(line, dotted, "unknown key (expected " + joined(allowed) + ")");
    }
}

const toml::table* CampaignParser::table(const toml::table& root, const std::string& key,
                                         bool is_required) const {
    const toml::node* n = root.get(key);
    if (!n) {
        if (is_required) fail(0, key, "missing required table [" + key + "]");
        return nullptr;
    }
    if (!n->is_table()) fail(*n, key, "expected a table, got " + std::string(typeName(n->type())));
    return n->as_table();
}

const toml::node* CampaignParser::required(const toml::table& t, const std::string& prefix,
                                           std::string_view key) const {
    const toml::node* n = t.get(key);
    if (!n) fail(t, prefix + "." + std::string(key), "missing required key");
    return n;
}

double CampaignParser::number(const toml::node& n, const std::string& key) const {
    double v = 0.0;
    if (const auto* i = n.as_integer())
        v = static_cast<double>(i->get());
    else if (const auto* f = n.as_floating_point())
        v = f->get();
    else
        fail(n, key, "expected a number, got " + std::string(typeName(n.type())));
    if (!std::isfinite(v)) fail(n, key, "must be a finite number, got " + fmt(v));
    return v;
}

std::int64_t CampaignParser::integer(const toml::node& n, const std::string& key) const {
    const auto* i = n.as_integer();
    if (!i) fail(n, key, "expected an integer, got " + std::string(typeName(n.type())));
    return i->get();
}

std::string CampaignParser::string(const toml::node& n, const std::string& key) const {
    const auto* s = n.as_string();
    if (!s) fail(n, key, "expected a string, got " + std::string(typeName(n.type())));
    return s->get();
}

void CampaignParser::readCampaign(const toml::table& t, Campaign& c) {
    checkKeys(t, "campaign", {"name", "description"});
    const toml::node& name = *required(t, "campaign", "name");
    c.name = string(name, "campaign.name");
    if (const std::string problem = campaignNameProblem(c.name); !problem.empty())
        fail(name, "campaign.name", problem);
    if (const toml::node* d = t.get("description"))
        c.description = string(*d, "campaign.description");
}

void CampaignParser::readModel(const toml::table* t, Campaign& c) {
    SimulationConfig& m = c.model_run;
    if (!t) return; // every [model] key has a default
    checkKeys(*t, "model", {"law", "n", "eta"});
    for (const char* k : {"law", "n", "eta"})
        m_lines["model." + std::string(k)] = t->get(k) ? lineOf(*t->get(k)) : lineOf(*t);
    if (const toml::node* n = t->get("law")) {
        const std::string law = string(*n, "model.law");
        if (law == "linear")
            m.law = ContactLawKind::Linear;
        else if (law == "hertz")
            m.law = ContactLawKind::Hertz;
        else if (law == "hertz-relative")
            m.law = ContactLawKind::HertzRelative;
        else
            fail(*n, "model.law",
                 "unknown contact law '" + law + "' (expected linear, hertz or hertz-relative)");
    }
    if (const toml::node* n = t->get("n")) {
        const std::int64_t v = integer(*n, "model.n");
        if (v <= 0 || v % 4 != 0 || static_cast<std::uint64_t>(v) > kMaxParticles)
            fail(*n, "model.n",
                 "must be a positive multiple of 4 (the four sizes of the mixture) and at most " +
                     std::to_string(kMaxParticles) + ", got " + std::to_string(v));
        m.n = static_cast<std::size_t>(v);
    }
    if (const toml::node* n = t->get("eta")) {
        m.eta = number(*n, "model.eta");
        if (m.eta < 0.0) fail(*n, "model.eta", "must be >= 0, got " + fmt(m.eta));
    }
}

void CampaignParser::readRun(const toml::table& t, Campaign& c) {
    SimulationConfig& m = c.model_run;
    checkKeys(t, "run",
              {"dt", "equilibrate_strain", "production_strain", "seeds", "checkpoint_interval_s",
               "max_attempts", "skin", "ensemble", "barostat_strain", "initial_nu"});
    for (const char* k : {"dt", "equilibrate_strain", "production_strain", "skin", "ensemble",
                          "barostat_strain", "initial_nu"})
        m_lines["run." + std::string(k)] = t.get(k) ? lineOf(*t.get(k)) : lineOf(t);

    if (const toml::node* n = t.get("ensemble")) {
        const std::string e = string(*n, "run.ensemble");
        if (e == "constant-volume")
            m.ensemble = Ensemble::ConstantVolume;
        else if (e == "constant-pressure")
            m.ensemble = Ensemble::ConstantPressure;
        else
            fail(*n, "run.ensemble",
                 "unknown ensemble '" + e + "' (expected constant-volume or constant-pressure)");
    }
    const bool cp = m.ensemble == Ensemble::ConstantPressure;
    for (const char* k : {"barostat_strain", "initial_nu"})
        if (const toml::node* n = t.get(k); n && !cp)
            fail(*n, "run." + std::string(k), "only for ensemble = \"constant-pressure\"");
    if (cp) m.nu = kDefaultInitialVolumeFraction;
    if (const toml::node* n = t.get("barostat_strain")) {
        m.barostat_strain = number(*n, "run.barostat_strain");
        if (m.barostat_strain <= 0.0)
            fail(*n, "run.barostat_strain", "must be > 0, got " + fmt(m.barostat_strain));
    }
    if (const toml::node* n = t.get("initial_nu")) {
        m.nu = number(*n, "run.initial_nu");
        if (!(m.nu > 0.0 && m.nu <= kMaxVolumeFraction))
            fail(*n, "run.initial_nu",
                 "must be in (0, " + fmt(kMaxVolumeFraction) + "], got " + fmt(m.nu));
    }

    if (const toml::node* n = t.get("dt")) {
        const double dt = number(*n, "run.dt");
        if (dt <= 0.0) fail(*n, "run.dt", "must be > 0, got " + fmt(dt));
        m.dt = dt;
    }
    const toml::node& eq = *required(t, "run", "equilibrate_strain");
    m.equilibrate_strain = number(eq, "run.equilibrate_strain");
    if (m.equilibrate_strain < 0.0)
        fail(eq, "run.equilibrate_strain", "must be >= 0, got " + fmt(m.equilibrate_strain));
    const toml::node& prod = *required(t, "run", "production_strain");
    m.production_strain = number(prod, "run.production_strain");
    if (m.production_strain <= 0.0)
        fail(prod, "run.production_strain", "must be > 0, got " + fmt(m.production_strain));

    if (const toml::node* n = t.get("seeds"))
        c.seeds = readSeeds(*n, "run.seeds");
    else
        c.seeds = {1};

    if (const toml::node* n = t.get("checkpoint_interval_s")) {
        c.checkpoint_interval_s = number(*n, "run.checkpoint_interval_s");
        if (c.checkpoint_interval_s <= 0.0)
            fail(*n, "run.checkpoint_interval_s",
                 "must be > 0, got " + fmt(c.checkpoint_interval_s));
    }
    if (const toml::node* n = t.get("max_attempts")) {
        const std::int64_t v = integer(*n, "run.max_attempts");
        if (v < 1 || v > kMaxAttempts)
            fail(*n, "run.max_attempts",
                 "must be in 1.." + std::to_string(kMaxAttempts) + ", got " + std::to_string(v));
        c.max_attempts = static_cast<int>(v);
    }
    if (const toml::node* n = t.get("skin")) {
        // The upper limit is the engine's; validate() reports it against this key.
        m.skin = number(*n, "run.skin");
        if (m.skin <= 0.0) fail(*n, "run.skin", "must be > 0, got " + fmt(m.skin));
    }
}

Axis CampaignParser::readList(const toml::array& a, const std::string& key) {
    Axis axis;
    axis.key = key;
    if (a.empty()) fail(a, key, "empty list: the grid needs at least one value");
    for (std::size_t i = 0; i < a.size(); ++i) {
        const toml::node& el = *a.get(i);
        axis.values.push_back(number(el, axis.keyOf(i)));
        axis.lines.push_back(lineOf(el));
    }
    return axis;
}

Axis CampaignParser::readLinearRange(const toml::table& t, const std::string& key) {
    checkKeys(t, key, {"from", "to", "step"});
    const double from = number(*required(t, key, "from"), key + ".from");
    const double to = number(*required(t, key, "to"), key + ".to");
    const toml::node& step_node = *required(t, key, "step");
    const double step = number(step_node, key + ".step");
    if (step <= 0.0) fail(step_node, key + ".step", "must be > 0, got " + fmt(step));
    if (from > to)
        fail(t, key,
             "empty range: from = " + fmt(from) + " is greater than to = " + fmt(to) +
                 " (ranges go upwards)");
    const double tolerance = kRangeTolerance * std::max(std::abs(from), std::abs(to));
    const double last = std::floor((to - from + tolerance) / step);
    if (!(last < static_cast<double>(kMaxAxisValues)))
        fail(step_node, key + ".step",
             "the range gives more than " + std::to_string(kMaxAxisValues) + " values");
    Axis axis;
    axis.key = key;
    axis.is_range = true;
    const auto count = static_cast<std::size_t>(last) + 1;
    for (std::size_t k = 0; k < count; ++k) {
        double v = roundDecimal(from + static_cast<double>(k) * step);
        if (k == 0) v = from;
        if (std::abs(v - to) <= tolerance) v = to;
        if (!axis.values.empty() && !(v > axis.values.back()))
            fail(step_node, key + ".step",
                 "is too small to give distinct values, got " + fmt(step));
        axis.values.push_back(v);
        axis.lines.push_back(lineOf(t));
    }
    return axis;
}

Axis CampaignParser::readLogRange(const toml::table& t, const std::string& key) {
    checkKeys(t, key, {"from", "to", "per_decade"});
    const toml::node& from_node = *required(t, key, "from");
    const toml::node& to_node = *required(t, key, "to");
    const double from = number(from_node, key + ".from");
    const double to = number(to_node, key + ".to");
    if (from <= 0.0) fail(from_node, key + ".from", "must be > 0, got " + fmt(from));
    if (to <= 0.0) fail(to_node, key + ".to", "must be > 0, got " + fmt(to));
    const toml::node& per_node = *required(t, key, "per_decade");
    const std::int64_t per_decade = integer(per_node, key + ".per_decade");
    if (per_decade <= 0)
        fail(per_node, key + ".per_decade",
             "must be a positive integer, got " + std::to_string(per_decade));
    const double log_from = std::log10(from);
    const double log_to = std::log10(to);
    const double sign = log_to >= log_from ? 1.0 : -1.0;
    const double span = std::abs(log_to - log_from) * static_cast<double>(per_decade);
    const double last = std::floor(span + kRangeTolerance * std::max(1.0, span));
    if (!(last < static_cast<double>(kMaxAxisValues)))
        fail(per_node, key + ".per_decade",
             "the range gives more than " + std::to_string(kMaxAxisValues) + " values");
    Axis axis;
    axis.key = key;
    axis.is_range = true;
    const auto count = static_cast<std::size_t>(last) + 1;
    for (std::size_t k = 0; k < count; ++k) {
        const double exponent =
            log_from + static_cast<double>(k) / static_cast<double>(per_decade) * sign;
        double v = std::pow(10.0, exponent);
        if (k == 0) v = from;
        // The end is exact when it lies on the grid, whatever the rounding of pow.
        if (k + 1 == count && std::abs(span - last) <= kRangeTolerance * std::max(1.0, span))
            v = to;
        axis.values.push_back(v);
        axis.lines.push_back(lineOf(t));
    }
    return axis;
}

std::vector<std::uint64_t> CampaignParser::readSeeds(const toml::node& n,
                                                     const std::string& key) const {
    const toml::array* a = n.as_array();
    if (!a) fail(n, key, "expected a list of integers, got " + std::string(typeName(n.type())));
    if (a->empty()) fail(n, key, "empty list: give at least one seed");
    std::vector<std::uint64_t> seeds;
    std::map<std::int64_t, std::size_t> seen;
    for (std::size_t i = 0; i < a->size(); ++i) {
        const std::string k = key + "[" + std::to_string(i) + "]";
        const toml::node& el = *a->get(i);
        const std::int64_t s = integer(el, k);
        if (s <= 0) fail(el, k, "must be a positive integer, got " + std::to_string(s));
        if (auto [it, fresh] = seen.emplace(s, i); !fresh)
            fail(el, k,
                 "duplicate of " + key + "[" + std::to_string(it->second) +
                     "] = " + std::to_string(s));
        seeds.push_back(static_cast<std::uint64_t>(s));
    }
    return seeds;
}

// [grid] points = [{nu = ..., gamma = ..., seeds = [...]}, ...]: explicit points, for topping up
// chosen state points with more seeds rather than a whole product grid.
void CampaignParser::readPoints(const toml::node& n, Campaign& c) {
    const bool cp = c.model_run.ensemble == Ensemble::ConstantPressure;
    const char* first = cp ? "pi" : "nu";
    const toml::array* a = n.as_array();
    if (!a)
        fail(n, "grid.points",
             "expected a list of tables {" + std::string(first) + " = ..., gamma = ...}, got " +
                 std::string(typeName(n.type())));
    if (a->empty()) fail(n, "grid.points", "empty list: give at least one point");
    std::map<std::tuple<double, double, std::uint64_t>, std::size_t> seen;
    for (std::size_t i = 0; i < a->size(); ++i) {
        const std::string key = "grid.points[" + std::to_string(i) + "]";
        const toml::node& el = *a->get(i);
        const toml::table* t = el.as_table();
        if (!t)
            fail(el, key,
                 "expected a table {" + std::string(first) + " = ..., gamma = ...}, got " +
                     std::string(typeName(el.type())));
        checkKeys(*t, key, {"nu", "pi", "gamma", "seeds"});
        if (cp && t->get("nu"))
            fail(*t->get("nu"), key + ".nu",
                 "a constant-pressure campaign's points give pi, not nu (the starting volume "
                 "fraction is run.initial_nu)");
        if (!cp && t->get("pi"))
            fail(*t->get("pi"), key + ".pi", "pi needs [run] ensemble = \"constant-pressure\"");
        GridPoint p;
        p.value = number(*required(*t, key, first), key + "." + first);
        p.gamma = number(*required(*t, key, "gamma"), key + ".gamma");
        if (!cp && !(p.value > 0.0 && p.value <= kMaxVolumeFraction))
            fail(*t->get("nu"), key + ".nu",
                 "nu must be in (0, " + fmt(kMaxVolumeFraction) + "], got " + fmt(p.value));
        if (cp && !(p.value > 0.0))
            fail(*t->get("pi"), key + ".pi", "pi must be > 0, got " + fmt(p.value));
        if (!(p.gamma > 0.0))
            fail(*t->get("gamma"), key + ".gamma", "gamma must be > 0, got " + fmt(p.gamma));
        if (const toml::node* s = t->get("seeds")) p.seeds = readSeeds(*s, key + ".seeds");
        for (std::uint64_t seed : p.seeds.empty() ? c.seeds : p.seeds)
            // alike to the 12 digits a task is keyed by: one task (as for the grid's lists)
            if (auto [it, fresh] = seen.emplace(
                    std::tuple(canonicalGridValue(p.value), canonicalGridValue(p.gamma), seed), i);
                !fresh)
                fail(el, key,
                     "repeats grid.points[" + std::to_string(it->second) + "] (" + first + " = " +
                         fmt(p.value) + ", gamma = " + fmt(p.gamma) + ", seed " +
                         std::to_string(seed) +
                         ", to the 12 significant digits a task is keyed by): each task is run "
                         "once");
        c.points.push_back(std::move(p));
        m_point_lines.push_back(lineOf(el));
    }
}

void CampaignParser::checkAxis(const Axis& axis) const {
    const bool is_nu = axis.key == "grid.nu";
    const bool is_pi = axis.key == "grid.pi";
    std::map<double, std::size_t> seen;
    for (std::size_t i = 0; i < axis.values.size(); ++i) {
        const double v = axis.values[i];
        const std::uint32_t line = axis.lines[i];
        // Range values are monotonic: only an end can be out of range.
        const std::string key =
            axis.is_range ? axis.key + (i == 0 ? ".from" : ".to") : axis.keyOf(i);
        if (is_nu && !(v > 0.0 && v <= kMaxVolumeFraction))
            fail(line, key, "nu must be in (0, " + fmt(kMaxVolumeFraction) + "], got " + fmt(v));
        if (is_pi && !(v > 0.0)) fail(line, key, "pi must be > 0, got " + fmt(v));
        if (!is_nu && !is_pi && !(v > 0.0)) fail(line, key, "gamma must be > 0, got " + fmt(v));
        // Tasks are keyed by the value to 12 significant digits (canonicalGridValue): two values
        // alike there would be one task, so they are a duplicate too.
        if (auto [it, fresh] = seen.emplace(canonicalGridValue(v), i); !fresh)
            fail(line, axis.keyOf(i),
                 "duplicate of " + axis.keyOf(it->second) + " = " + fmt(axis.values[it->second]) +
                     (axis.values[it->second] == v
                          ? std::string()
                          : " to the 12 significant digits a task is keyed by") +
                     " (each grid point is run once per seed)");
    }
}

Axis CampaignParser::readAxis(const toml::table& grid, std::string_view name) {
    const std::string key = "grid." + std::string(name);
    const toml::node& n = *required(grid, "grid", name);
    Axis axis;
    if (const toml::array* a = n.as_array())
        axis = readList(*a, key);
    else if (const toml::table* t = n.as_table())
        // pi takes either range; nu is linear and gamma logarithmic
        axis = name == "nu" || (name == "pi" && !t->contains("per_decade"))
                   ? readLinearRange(*t, key)
                   : readLogRange(*t, key);
    else
        fail(n, key,
             "expected a list of numbers or a range table, got " + std::string(typeName(n.type())));
    checkAxis(axis);
    return axis;
}

// The engine's validate() has the last word (time-step resolution, box size, number of samples);
// its message names its parameter, which is mapped back to the campaign key.
void CampaignParser::validateGrid(const Campaign& c) const {
    const bool cp = c.model_run.ensemble == Ensemble::ConstantPressure;
    const std::vector<double>& first = cp ? c.pi : c.nu;
    const char* first_name = cp ? "pi" : "nu";
    for (std::size_t i = 0; i < first.size(); ++i) {
        for (std::size_t j = 0; j < c.gamma.size(); ++j) {
            SimulationConfig task = c.model_run;
            (cp ? task.pi_target : task.nu) = first[i];
            task.shear_rate = c.gamma[j];
            task.seed = c.seeds.front(); // validate() does not depend on the seed
            try {
                validate(task);
            } catch (const Error& e) {
                const std::string message = e.what();
                auto starts = [&](std::string_view p) { return message.rfind(p, 0) == 0; };
                std::string key = "grid";
                std::uint32_t line = 0;
                if (starts(first_name)) {
                    key = m_nu.keyOf(i);
                    line = m_nu.lines[i];
                } else if (starts("gamma") || starts("the run would take")) {
                    key = m_gamma.keyOf(j);
                    line = m_gamma.lines[j];
                } else {
                    static const std::pair<std::string_view, std::string_view> keys[] = {
                        {"n ", "model.n"},
                        {"the box", "model.n"},
                        {"eta", "model.eta"},
                        {"dt", "run.dt"},
                        {"equil-strain", "run.equilibrate_strain"},
                        {"prod-strain", "run.production_strain"},
                        {"skin", "run.skin"},
                        {"nu", "run.initial_nu"},
                        {"barostat-strain", "run.barostat_strain"},
                    };
                    for (auto [prefix, k] : keys) {
                        if (!starts(prefix)) continue;
                        key = k;
                        auto it = m_lines.find(key);
                        line = it == m_lines.end() ? 0 : it->second;
                        break;
                    }
                }
                fail(line, key,
                     message + " (at " + first_name + " = " + fmt(first[i]) +
                         ", gamma = " + fmt(c.gamma[j]) + ")");
            }
        }
    }
}

// As validateGrid, for explicit points: an engine error names the point it came from.
void CampaignParser::validatePoints(const Campaign& c) const {
    const bool cp = c.model_run.ensemble == Ensemble::ConstantPressure;
    for (std::size_t i = 0; i < c.points.size(); ++i) {
        SimulationConfig task = c.model_run;
        (cp ? task.pi_target : task.nu) = c.points[i].value;
        task.shear_rate = c.points[i].gamma;
        task.seed = c.seeds.front();
        try {
            validate(task);
        } catch (const Error& e) {
            fail(m_point_lines[i], "grid.points[" + std::to_string(i) + "]", e.what());
        }
    }
}

Campaign CampaignParser::parse(std::string_view text) {
    toml::table root;
    try {
        root = toml::parse(text, m_source);
    } catch (const toml::parse_error& e) {
        std::string what(e.description());
        what = what.substr(0, what.find('\n'));
        fail(e.source().begin.line, "TOML syntax error", what);
    }
    Campaign c;
    c.text = std::string(text);
    checkKeys(root, "", {"campaign", "model", "run", "grid"});
    readCampaign(*table(root, "campaign", true), c);
    readModel(table(root, "model", false), c);
    readRun(*table(root, "run", true), c);
    const toml::table& grid = *table(root, "grid", true);
    checkKeys(grid, "grid", {"nu", "pi", "gamma", "points"});
    const bool cp = c.model_run.ensemble == Ensemble::ConstantPressure;
    if (const toml::node* points = grid.get("points")) {
        if (grid.get("nu") || grid.get("pi") || grid.get("gamma"))
            fail(*points, "grid.points",
                 std::string("give either points or the ") + (cp ? "pi" : "nu") +
                     " and gamma axes, not both");
        readPoints(*points, c);
        double tasks = 0.0;
        for (const GridPoint& p : c.points)
            tasks += static_cast<double>(p.seeds.empty() ? c.seeds.size() : p.seeds.size());
        if (tasks > static_cast<double>(kMaxTasks))
            fail(*points, "grid.points",
                 "the campaign has " + fmt(tasks) + " tasks, more than " +
                     std::to_string(kMaxTasks));
        validatePoints(c);
        return c;
    }
    // Constant volume sweeps nu, constant pressure sweeps pi; one of them, never both.
    const toml::node* nu_node = grid.get("nu");
    const toml::node* pi_node = grid.get("pi");
    if (nu_node && pi_node)
        fail(*pi_node, "grid.pi",
             "give either nu (constant volume) or pi (constant pressure), not both");
    if (pi_node && !cp)
        fail(*pi_node, "grid.pi", "pi needs [run] ensemble = \"constant-pressure\"");
    if (nu_node && cp)
        fail(*nu_node, "grid.nu",
             "a constant-pressure campaign sweeps pi, not nu (the starting volume fraction is "
             "run.initial_nu)");
    m_nu = readAxis(grid, cp ? "pi" : "nu");
    m_gamma = readAxis(grid, "gamma");
    (cp ? c.pi : c.nu) = m_nu.values;
    c.gamma = m_gamma.values;
    const double tasks = static_cast<double>(m_nu.values.size()) *
                         static_cast<double>(c.gamma.size()) * static_cast<double>(c.seeds.size());
    if (tasks > static_cast<double>(kMaxTasks))
        fail(grid, "grid",
             "the campaign has " + fmt(tasks) + " tasks (" + (cp ? "pi" : "nu") +
                 " x gamma x seeds), more than " + std::to_string(kMaxTasks));
    validateGrid(c);
    return c;
}

std::string sourceOf(const Campaign& c) {
    return c.path.empty() ? "campaign " + c.name : c.path.string();
}

} // namespace

std::string campaignNameProblem(std::string_view name) {
    // The name becomes part of file names and CLI arguments.
    const bool ok_chars = std::all_of(name.begin(), name.end(), [](char ch) {
        return (ch >= 'A' && ch <= 'Z') || (ch >= 'a' && ch <= 'z') || (ch >= '0' && ch <= '9') ||
               ch == '_' || ch == '-';
    });
    if (name.empty() || name.size() > kMaxNameLength || !ok_chars)
        return "must be 1 to " + std::to_string(kMaxNameLength) +
               " characters from A-Z, a-z, 0-9, '_' and '-', got '" + std::string(name) + "'";
    return {};
}

Campaign parseCampaign(std::string_view text, const std::string& source_name) {
    return CampaignParser(source_name).parse(text);
}

Campaign loadCampaign(const std::filesystem::path& path) {
    std::error_code ec;
    if (!std::filesystem::exists(path, ec))
        throwInvalid(oneLine(path.string() + ": cannot read the campaign file: it does not exist"));
    if (!std::filesystem::is_regular_file(path, ec))
        throwInvalid(
            oneLine(path.string() + ": cannot read the campaign file: not a regular file"));
    std::ifstream in(path, std::ios::binary);
    if (!in.is_open())
        throwInvalid(oneLine(path.string() + ": cannot read the campaign file: " +
                             std::generic_category().message(errno)));
    const std::string text{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
    if (in.bad()) throwInvalid(oneLine(path.string() + ": cannot read the campaign file"));
    Campaign c = parseCampaign(text, path.string());
    c.path = path;
    return c;
}

std::vector<SimulationConfig> expandTasks(const Campaign& c) {
    const bool cp = c.model_run.ensemble == Ensemble::ConstantPressure;
    // The product grid is a list of points too, in nu- (pi-) major order, with the campaign's
    // seeds; one loop then builds and checks every task.
    std::vector<GridPoint> points = c.points;
    if (points.empty())
        for (double value : cp ? c.pi : c.nu)
            for (double gamma : c.gamma)
                points.push_back({value, gamma, {}});
    if (points.empty() || c.seeds.empty())
        throwInvalid(oneLine(sourceOf(c) + ": grid: the campaign has no tasks"));
    std::vector<SimulationConfig> tasks;
    for (const GridPoint& p : points)
        for (std::uint64_t seed : p.seeds.empty() ? c.seeds : p.seeds) {
            SimulationConfig task = c.model_run;
            (cp ? task.pi_target : task.nu) = p.value;
            task.shear_rate = p.gamma;
            task.seed = seed;
            try {
                validate(task);
            } catch (const Error& e) {
                throwInvalid(oneLine(sourceOf(c) + ": task " + (cp ? "pi" : "nu") + " = " +
                                     fmt(p.value) + ", gamma = " + fmt(p.gamma) + ", seed " +
                                     std::to_string(seed) + ": " + e.what()));
            }
            tasks.push_back(task);
        }
    return tasks;
}

} // namespace jamsweep
