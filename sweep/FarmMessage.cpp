#include "sweep/FarmMessage.hpp"

#include <bit>
#include <cstring>
#include <type_traits>

#include "engine/Error.hpp"

namespace jamsweep {

static_assert(std::endian::native == std::endian::little,
              "farm messages carry native bytes; ranks are assumed little endian");
// A member added to one of these must be added to its encoding below (then update the size).
static_assert(sizeof(SimulationConfig) == 120, "SimulationConfig changed: update FarmMessage.cpp");
static_assert(sizeof(SimulationResult) == 512, "SimulationResult changed: update FarmMessage.cpp");
static_assert(sizeof(Estimate) == 40, "Estimate changed: update FarmMessage.cpp");
static_assert(sizeof(RelaxationReport) == 24, "RelaxationReport changed: update FarmMessage.cpp");

namespace {

class Writer {
public:
    template <class T>
    Writer& put(const T& v) {
        static_assert(std::is_trivially_copyable_v<T>);
        const auto* p = reinterpret_cast<const char*>(&v);
        m_bytes.insert(m_bytes.end(), p, p + sizeof v);
        return *this;
    }
    Writer& put(const std::string& s) {
        put(static_cast<std::uint64_t>(s.size()));
        m_bytes.insert(m_bytes.end(), s.begin(), s.end());
        return *this;
    }
    FarmBytes take() { return std::move(m_bytes); }

private:
    FarmBytes m_bytes;
};

class Reader {
public:
    explicit Reader(const FarmBytes& bytes) : m_bytes(bytes) {}
    template <class T>
    T get() {
        static_assert(std::is_trivially_copyable_v<T>);
        T v;
        std::memcpy(&v, take(sizeof v), sizeof v);
        return v;
    }
    std::string getString() {
        const auto n = get<std::uint64_t>();
        if (n > m_bytes.size()) truncated();
        const char* p = take(static_cast<std::size_t>(n));
        return std::string(p, p + n);
    }
    void finish() const {
        if (m_at != m_bytes.size())
            throw Error(ErrorCode::Internal, "farm message: trailing bytes");
    }

private:
    const char* take(std::size_t n) {
        if (m_bytes.size() - m_at < n) truncated();
        const char* p = m_bytes.data() + m_at;
        m_at += n;
        return p;
    }
    [[noreturn]] static void truncated() {
        throw Error(ErrorCode::Internal, "farm message: truncated");
    }

    const FarmBytes& m_bytes;
    std::size_t m_at = 0;
};

void putConfig(Writer& w, const SimulationConfig& c) {
    w.put(static_cast<std::uint64_t>(c.n)).put(static_cast<std::int32_t>(c.law)).put(c.eta);
    w.put(c.nu).put(c.shear_rate).put(static_cast<std::uint8_t>(c.dt.has_value()));
    w.put(c.dt.value_or(0.0)).put(c.seed).put(c.equilibrate_strain).put(c.production_strain);
    w.put(c.skin).put(c.sample_interval);
    w.put(static_cast<std::int32_t>(c.ensemble)).put(c.pi_target).put(c.barostat_strain);
}

SimulationConfig getConfig(Reader& r) {
    SimulationConfig c;
    c.n = static_cast<std::size_t>(r.get<std::uint64_t>());
    c.law = static_cast<ContactLawKind>(r.get<std::int32_t>());
    c.eta = r.get<double>();
    c.nu = r.get<double>();
    c.shear_rate = r.get<double>();
    const bool has_dt = r.get<std::uint8_t>() != 0;
    const double dt = r.get<double>();
    if (has_dt) c.dt = dt;
    c.seed = r.get<std::uint64_t>();
    c.equilibrate_strain = r.get<double>();
    c.production_strain = r.get<double>();
    c.skin = r.get<double>();
    c.sample_interval = r.get<std::uint64_t>();
    c.ensemble = static_cast<Ensemble>(r.get<std::int32_t>());
    c.pi_target = r.get<double>();
    c.barostat_strain = r.get<double>();
    return c;
}

void putEstimate(Writer& w, const Estimate& e) {
    w.put(e.mean).put(e.error).put(e.effective_samples).put(e.samples);
    w.put(static_cast<std::uint8_t>(e.converged));
}

Estimate getEstimate(Reader& r) {
    Estimate e;
    e.mean = r.get<double>();
    e.error = r.get<double>();
    e.effective_samples = r.get<double>();
    e.samples = r.get<std::uint64_t>();
    e.converged = r.get<std::uint8_t>() != 0;
    return e;
}

void putResult(Writer& w, const SimulationResult& s) {
    for (const Estimate& e : s.estimates)
        putEstimate(w, e);
    w.put(s.strain).put(s.steps).put(s.wall_s).put(s.preparation_s).put(s.particle_steps_per_s);
    w.put(s.neighbour_builds).put(s.box_side).put(s.dt).put(s.sample_interval);
    w.put(static_cast<std::int32_t>(s.preparation.iterations)).put(s.preparation.max_force);
    w.put(s.preparation.max_overlap);
    w.put(static_cast<std::uint8_t>(s.nu.has_value()));
    if (s.nu) putEstimate(w, *s.nu);
    w.put(s.sigma_pi_correlation);
}

SimulationResult getResult(Reader& r) {
    SimulationResult s;
    for (Estimate& e : s.estimates)
        e = getEstimate(r);
    s.strain = r.get<double>();
    s.steps = r.get<std::uint64_t>();
    s.wall_s = r.get<double>();
    s.preparation_s = r.get<double>();
    s.particle_steps_per_s = r.get<double>();
    s.neighbour_builds = r.get<std::uint64_t>();
    s.box_side = r.get<double>();
    s.dt = r.get<double>();
    s.sample_interval = r.get<std::uint64_t>();
    s.preparation.iterations = r.get<std::int32_t>();
    s.preparation.max_force = r.get<double>();
    s.preparation.max_overlap = r.get<double>();
    if (r.get<std::uint8_t>() != 0) s.nu = getEstimate(r);
    s.sigma_pi_correlation = r.get<double>();
    return s;
}

} // namespace

FarmBytes encode(const HelloMessage& m) {
    Writer w;
    w.put(static_cast<std::int32_t>(m.slots)).put(m.pid).put(m.host).put(m.code_version);
    return w.take();
}

FarmBytes encode(const HeartbeatMessage& m) {
    Writer w;
    w.put(static_cast<std::uint8_t>(m.stopping))
        .put(static_cast<std::uint64_t>(m.strain_done.size()));
    for (const auto& [task, strain] : m.strain_done)
        w.put(task).put(strain);
    return w.take();
}

FarmBytes encode(const AssignMessage& m) {
    Writer w;
    w.put(m.task_id).put(m.spec.key).put(m.spec.hash);
    putConfig(w, m.spec.config);
    w.put(m.spec.cost).put(m.spec.run_file).put(m.run_file).put(m.checkpoint_interval_s);
    return w.take();
}

FarmBytes encode(const OutcomeMessage& m) {
    const TaskOutcome& o = m.outcome;
    Writer w;
    w.put(m.task_id).put(static_cast<std::int32_t>(o.kind)).put(o.error).put(o.wall_s).put(o.cpu_s);
    w.put(static_cast<std::uint8_t>(o.resumed)).put(o.resumed_from_version).put(o.resumed_step);
    w.put(static_cast<std::uint8_t>(o.run_cpu_s.has_value())).put(o.run_cpu_s.value_or(0.0));
    putResult(w, o.result);
    return w.take();
}

HelloMessage decodeHello(const FarmBytes& bytes) {
    Reader r(bytes);
    HelloMessage m;
    m.slots = r.get<std::int32_t>();
    m.pid = r.get<std::int64_t>();
    m.host = r.getString();
    m.code_version = r.getString();
    r.finish();
    return m;
}

HeartbeatMessage decodeHeartbeat(const FarmBytes& bytes) {
    Reader r(bytes);
    HeartbeatMessage m;
    m.stopping = r.get<std::uint8_t>() != 0;
    const auto n = r.get<std::uint64_t>();
    if (n > bytes.size()) throw Error(ErrorCode::Internal, "farm message: truncated");
    for (std::uint64_t i = 0; i < n; ++i) {
        const auto task = r.get<std::int64_t>();
        m.strain_done.emplace_back(task, r.get<double>());
    }
    r.finish();
    return m;
}

AssignMessage decodeAssign(const FarmBytes& bytes) {
    Reader r(bytes);
    AssignMessage m;
    m.task_id = r.get<std::int64_t>();
    m.spec.key = r.getString();
    m.spec.hash = r.getString();
    m.spec.config = getConfig(r);
    m.spec.cost = r.get<double>();
    m.spec.run_file = r.getString();
    m.run_file = r.getString();
    m.checkpoint_interval_s = r.get<double>();
    r.finish();
    return m;
}

OutcomeMessage decodeOutcome(const FarmBytes& bytes) {
    Reader r(bytes);
    OutcomeMessage m;
    TaskOutcome& o = m.outcome;
    m.task_id = r.get<std::int64_t>();
    o.kind = static_cast<TaskOutcome::Kind>(r.get<std::int32_t>());
    o.error = r.getString();
    o.wall_s = r.get<double>();
    o.cpu_s = r.get<double>();
    o.resumed = r.get<std::uint8_t>() != 0;
    o.resumed_from_version = r.getString();
    o.resumed_step = r.get<std::uint64_t>();
    const bool has_run_cpu = r.get<std::uint8_t>() != 0;
    const double run_cpu = r.get<double>();
    if (has_run_cpu) o.run_cpu_s = run_cpu;
    o.result = getResult(r);
    r.finish();
    return m;
}

} // namespace jamsweep
