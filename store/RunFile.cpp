// The run file through HDF5's C API. Every handle is owned by a Handle; every HDF5 failure
// becomes a Failure carrying the innermost message of HDF5's error stack, and write() and read()
// turn it into Error(Storage, "<path>: <reason>").
#include "store/RunFile.hpp"

#include <fcntl.h>
#include <hdf5.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstddef>
#include <mutex>
#include <stdexcept>
#include <system_error>

#include "engine/Error.hpp"
#include "jamsweep_version.hpp" // generated at build time

namespace jamsweep {

void RunParameters::set(std::string key, AttributeValue value) {
    for (auto& [k, v] : values)
        if (k == key) {
            v = std::move(value);
            return;
        }
    values.emplace_back(std::move(key), std::move(value));
}

const AttributeValue* RunParameters::find(std::string_view key) const {
    for (const auto& [k, v] : values)
        if (k == key) return &v;
    return nullptr;
}

void TimeSeries::append(const Sample& s) {
    step.push_back(s.step);
    strain.push_back(s.strain);
    for (int o = 0; o < kObservableCount; ++o)
        values[o].push_back(s.values[o]);
    if (s.nu) nu.push_back(*s.nu);
}

Sample TimeSeries::sample(std::size_t i) const {
    if (i >= size()) throw Error(ErrorCode::Internal, "time series sample index out of range");
    Sample s;
    s.step = step[i];
    s.strain = strain[i];
    for (int o = 0; o < kObservableCount; ++o)
        s.values[o] = values[o][i];
    if (i < nu.size()) s.nu = nu[i];
    return s;
}

void TimeSeries::truncate(std::size_t n) {
    if (n >= size()) return;
    step.resize(n);
    strain.resize(n);
    for (auto& v : values)
        v.resize(n);
    if (nu.size() > n) nu.resize(n);
}

namespace {

struct Failure : std::runtime_error {
    using std::runtime_error::runtime_error;
};

// The most specific message on HDF5's error stack (its innermost entry); clears the stack.
std::string hdf5Detail() {
    std::string detail;
    H5Ewalk2(
        H5E_DEFAULT, H5E_WALK_UPWARD,
        [](unsigned n, const H5E_error2_t* e, void* data) -> herr_t {
            try {
                if (n == 0 && e->desc != nullptr) *static_cast<std::string*>(data) = e->desc;
                return 0;
            } catch (...) { // never let an exception cross the C library
                return -1;
            }
        },
        &detail);
    H5Eclear2(H5E_DEFAULT);
    return detail;
}

[[noreturn]] void fail(const std::string& what) {
    const std::string detail = hdf5Detail();
    throw Failure(detail.empty() ? what : what + ": " + detail);
}

void succeed(herr_t status, const std::string& what) {
    if (status < 0) fail(what);
}

class Handle {
public:
    using Closer = herr_t (*)(hid_t);
    Handle(hid_t id, Closer closer, const std::string& what) : m_id(id), m_closer(closer) {
        if (id < 0) fail(what);
    }
    ~Handle() {
        if (m_id >= 0) m_closer(m_id);
    }
    Handle(Handle&& other) noexcept
        : m_id(std::exchange(other.m_id, H5I_INVALID_HID)), m_closer(other.m_closer) {}
    Handle(const Handle&) = delete;
    Handle& operator=(const Handle&) = delete;
    Handle& operator=(Handle&&) = delete;

    hid_t id() const noexcept { return m_id; }
    // Closing a file writes its metadata, so it can fail and must be checked.
    void close(const std::string& what) {
        if (m_closer(std::exchange(m_id, H5I_INVALID_HID)) < 0) fail(what);
    }

private:
    hid_t m_id;
    Closer m_closer;
};

// One HDF5 caller at a time: harmless with the thread-safe build (which has a global lock
// anyway) and required with a build that is not thread-safe.
std::mutex& hdf5Mutex() {
    static std::mutex mutex;
    return mutex;
}

// HDF5's automatic error printing off while this store calls it (its failures become Error, with
// their own message), and whatever handler the process had put back afterwards: the handler is
// the library's, shared with any other HDF5 user in the process. Taken under hdf5Mutex().
class QuietHdf5Errors {
public:
    // A handler HDF5 cannot return (one installed with H5Eset_auto1) is left off afterwards:
    // restoring "none" would be no better.
    QuietHdf5Errors() : m_saved(H5Eget_auto2(H5E_DEFAULT, &m_function, &m_data) >= 0) {
        H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
    }
    ~QuietHdf5Errors() {
        if (m_saved) H5Eset_auto2(H5E_DEFAULT, m_function, m_data);
    }
    QuietHdf5Errors(const QuietHdf5Errors&) = delete;
    QuietHdf5Errors& operator=(const QuietHdf5Errors&) = delete;

private:
    H5E_auto2_t m_function = nullptr;
    void* m_data = nullptr;
    bool m_saved;
};

template <class T>
struct Hdf5Type;
template <>
struct Hdf5Type<double> {
    static hid_t memory() { return H5T_NATIVE_DOUBLE; }
    static hid_t file() { return H5T_IEEE_F64LE; }
    static constexpr H5T_class_t kClass = H5T_FLOAT;
};
template <>
struct Hdf5Type<std::uint64_t> {
    static hid_t memory() { return H5T_NATIVE_UINT64; }
    static hid_t file() { return H5T_STD_U64LE; }
    static constexpr H5T_class_t kClass = H5T_INTEGER;
};
template <>
struct Hdf5Type<std::uint32_t> {
    static hid_t memory() { return H5T_NATIVE_UINT32; }
    static hid_t file() { return H5T_STD_U32LE; }
    static constexpr H5T_class_t kClass = H5T_INTEGER;
};
template <>
struct Hdf5Type<std::int64_t> {
    static hid_t memory() { return H5T_NATIVE_INT64; }
    static hid_t file() { return H5T_STD_I64LE; }
    static constexpr H5T_class_t kClass = H5T_INTEGER;
};
template <>
struct Hdf5Type<int> {
    static_assert(sizeof(int) == 4);
    static hid_t memory() { return H5T_NATIVE_INT; }
    static hid_t file() { return H5T_STD_I32LE; }
    static constexpr H5T_class_t kClass = H5T_INTEGER;
};

// Fixed-length, NUL-terminated UTF-8 holding exactly `size` bytes. Written strings are fixed
// length because they are then stored in the checksummed object header; variable-length ones
// live in the global heap, which has no checksum.
Handle fixedStringType(std::size_t size) {
    Handle type(H5Tcopy(H5T_C_S1), H5Tclose, "cannot create the string type");
    succeed(H5Tset_size(type.id(), size + 1), "cannot create the string type");
    succeed(H5Tset_strpad(type.id(), H5T_STR_NULLTERM), "cannot create the string type");
    succeed(H5Tset_cset(type.id(), H5T_CSET_UTF8), "cannot create the string type");
    return type;
}

// The on-disk record of one blocking level; has_pending is a bool in memory.
struct LevelRecord {
    std::uint64_t count;
    double mean;
    double m2;
    std::uint8_t has_pending;
    double pending;
};
constexpr std::size_t kLevelFileSize = 33; // 8 + 8 + 8 + 1 + 8, packed
constexpr std::array<const char*, 5> kLevelMembers = {"count", "mean", "m2", "has_pending",
                                                      "pending"};

Handle levelMemoryType() {
    Handle t(H5Tcreate(H5T_COMPOUND, sizeof(LevelRecord)), H5Tclose, "cannot create level type");
    const std::string what = "cannot create level type";
    succeed(H5Tinsert(t.id(), "count", HOFFSET(LevelRecord, count), H5T_NATIVE_UINT64), what);
    succeed(H5Tinsert(t.id(), "mean", HOFFSET(LevelRecord, mean), H5T_NATIVE_DOUBLE), what);
    succeed(H5Tinsert(t.id(), "m2", HOFFSET(LevelRecord, m2), H5T_NATIVE_DOUBLE), what);
    succeed(H5Tinsert(t.id(), "has_pending", HOFFSET(LevelRecord, has_pending), H5T_NATIVE_UINT8),
            what);
    succeed(H5Tinsert(t.id(), "pending", HOFFSET(LevelRecord, pending), H5T_NATIVE_DOUBLE), what);
    return t;
}

// Packed and little-endian, so the file does not depend on the writer's struct padding.
Handle levelFileType() {
    Handle t(H5Tcreate(H5T_COMPOUND, kLevelFileSize), H5Tclose, "cannot create level type");
    const std::string what = "cannot create level type";
    succeed(H5Tinsert(t.id(), "count", 0, H5T_STD_U64LE), what);
    succeed(H5Tinsert(t.id(), "mean", 8, H5T_IEEE_F64LE), what);
    succeed(H5Tinsert(t.id(), "m2", 16, H5T_IEEE_F64LE), what);
    succeed(H5Tinsert(t.id(), "has_pending", 24, H5T_STD_U8LE), what);
    succeed(H5Tinsert(t.id(), "pending", 25, H5T_IEEE_F64LE), what);
    return t;
}

// The checkpoint's members, listed once so that writing and reading cannot drift apart.
template <class Owner, class T>
using Field = std::pair<const char*, T Owner::*>;
using DoubleArray = std::vector<double>;
using IndexArray = std::vector<std::uint32_t>;
constexpr std::array<Field<ParticleState, DoubleArray>, 10> kParticleArrays = {{
    {"x", &ParticleState::x},
    {"y", &ParticleState::y},
    {"z", &ParticleState::z},
    {"vx", &ParticleState::vx},
    {"vy", &ParticleState::vy},
    {"vz", &ParticleState::vz},
    {"fx", &ParticleState::fx},
    {"fy", &ParticleState::fy},
    {"fz", &ParticleState::fz},
    {"radius", &ParticleState::radius},
}};
constexpr std::array<Field<SimulationSnapshot, DoubleArray>, 3> kDispArrays = {{
    {"disp_x", &SimulationSnapshot::disp_x},
    {"disp_y", &SimulationSnapshot::disp_y},
    {"disp_z", &SimulationSnapshot::disp_z},
}};
constexpr std::array<Field<SimulationSnapshot, IndexArray>, 3> kListArrays = {{
    {"list_start", &SimulationSnapshot::list_start},
    {"list_neighbours", &SimulationSnapshot::list_neighbours},
    {"list_image_pairs", &SimulationSnapshot::list_image_pairs},
}};
constexpr std::array<Field<SimulationSnapshot, double>, 8> kDoubleScalars = {{
    {"lx", &SimulationSnapshot::lx},
    {"ly", &SimulationSnapshot::ly},
    {"lz", &SimulationSnapshot::lz},
    {"offset", &SimulationSnapshot::offset},
    {"since_build", &SimulationSnapshot::since_build},
    {"list_offset_at_build", &SimulationSnapshot::list_offset_at_build},
    {"preparation_s", &SimulationSnapshot::preparation_s},
    {"stepping_s", &SimulationSnapshot::stepping_s},
}};
constexpr std::array<Field<SimulationSnapshot, std::uint64_t>, 2> kCountScalars = {{
    {"step", &SimulationSnapshot::step},
    {"list_builds", &SimulationSnapshot::list_builds},
}};
constexpr std::array<Field<RelaxationReport, double>, 2> kPreparationDoubles = {{
    {"preparation_max_force", &RelaxationReport::max_force},
    {"preparation_max_overlap", &RelaxationReport::max_overlap},
}};
constexpr const char* kPreparationIterations = "preparation_iterations";
// Layout 2 (constant pressure): the barostat's scalars, as attributes of /checkpoint.
constexpr std::array<Field<BarostatSnapshot, double>, 3> kBarostatScalars = {{
    {"barostat_rate", &BarostatSnapshot::rate},
    {"barostat_lz_at_build", &BarostatSnapshot::lz_at_build},
    {"barostat_dilation", &BarostatSnapshot::dilation},
}};
constexpr const char* kNuName = "nu"; // /observables/nu and /checkpoint/stats/nu, layout 2
// Optional in either layout: checkpoints written before it existed lack it.
constexpr const char* kSigmaPiName = "sigma_pi_comoment"; // /checkpoint/stats/sigma_pi_comoment

// A member added to the snapshot (or the report or a level) must be added to the tables above,
// to the level record and to docs/runfile.md; these catch the change at compile time.
static_assert(sizeof(ParticleState) == 10 * sizeof(DoubleArray) + sizeof(IndexArray)); // + id
static_assert(sizeof(RelaxationReport) == 8 + 2 * sizeof(double)); // the int is padded to 8
static_assert(sizeof(BlockingAccumulator::Level) == 5 * sizeof(double));
static_assert(sizeof(BarostatSnapshot) ==
              kBarostatScalars.size() * sizeof(double) +
                  sizeof(std::vector<BlockingAccumulator::Level>)); // + nu_stats
static_assert(sizeof(SimulationSnapshot) ==
              sizeof(ParticleState) + 3 * sizeof(DoubleArray) +
                  kListArrays.size() * sizeof(IndexArray) + kDoubleScalars.size() * sizeof(double) +
                  kCountScalars.size() * 8 + sizeof(SimulationSnapshot::stats) +
                  sizeof(SimulationSnapshot::sigma_pi_comoment) + sizeof(RelaxationReport) +
                  sizeof(std::optional<BarostatSnapshot>));

constexpr const char* kLayoutAttribute = "jamsweep_run_file";
constexpr const char* kCreator = "jamsweep";
constexpr hsize_t kChunk = 16384; // elements per chunk: 128 KiB of doubles
constexpr unsigned kMaxCompactAttributes = 65535;

// ---------------------------------------------------------------------------------------- write

Handle createGroup(hid_t loc, const std::string& name, const std::string& where,
                   hid_t gcpl = H5P_DEFAULT) {
    return Handle(H5Gcreate2(loc, name.c_str(), H5P_DEFAULT, gcpl, H5P_DEFAULT), H5Gclose,
                  "cannot create group " + where);
}

template <class T>
void writeAttribute(hid_t obj, const char* name, const T& value, const std::string& where) {
    const std::string what = "cannot write attribute " + where + "@" + name;
    Handle space(H5Screate(H5S_SCALAR), H5Sclose, what);
    Handle attr(H5Acreate2(obj, name, Hdf5Type<T>::file(), space.id(), H5P_DEFAULT, H5P_DEFAULT),
                H5Aclose, what);
    succeed(H5Awrite(attr.id(), Hdf5Type<T>::memory(), &value), what);
}

void writeStringAttribute(hid_t obj, const char* name, const std::string& value,
                          const std::string& where) {
    const std::string what = "cannot write attribute " + where + "@" + name;
    Handle type = fixedStringType(value.size());
    Handle space(H5Screate(H5S_SCALAR), H5Sclose, what);
    Handle attr(H5Acreate2(obj, name, type.id(), space.id(), H5P_DEFAULT, H5P_DEFAULT), H5Aclose,
                what);
    succeed(H5Awrite(attr.id(), type.id(), value.c_str()), what);
}

bool deflateAvailable() {
    return H5Zfilter_avail(H5Z_FILTER_DEFLATE) > 0 && H5Zfilter_avail(H5Z_FILTER_SHUFFLE) > 0;
}

// Every non-empty dataset is chunked with a Fletcher-32 checksum, so that damaged data is refused
// on reading rather than resumed from (HDF5 checksums only the metadata by itself). The time
// series are also shuffled and deflated, both lossless: neighbouring samples are alike.
Handle datasetCreation(hsize_t n, bool compress, const std::string& what) {
    Handle dcpl(H5Pcreate(H5P_DATASET_CREATE), H5Pclose, what);
    if (n == 0) return dcpl; // a 0-length dataset stays contiguous: chunks cannot be empty
    const hsize_t chunk[1] = {std::min(n, kChunk)};
    succeed(H5Pset_chunk(dcpl.id(), 1, chunk), what);
    if (compress && deflateAvailable()) {
        succeed(H5Pset_shuffle(dcpl.id()), what);
        succeed(H5Pset_deflate(dcpl.id(), 4), what);
    }
    succeed(H5Pset_fletcher32(dcpl.id()), what);
    return dcpl;
}

// A 1-D dataset of n elements; n = 0 gives a 0-length dataset.
void writeElements(hid_t loc, const std::string& name, hid_t file_type, hid_t memory_type,
                   hsize_t n, const void* data, bool compress, const std::string& where) {
    const std::string what = "cannot write dataset " + where;
    const hsize_t dims[1] = {n};
    Handle space(H5Screate_simple(1, dims, nullptr), H5Sclose, what);
    Handle dcpl = datasetCreation(n, compress, what);
    Handle dset(
        H5Dcreate2(loc, name.c_str(), file_type, space.id(), H5P_DEFAULT, dcpl.id(), H5P_DEFAULT),
        H5Dclose, what);
    if (n > 0) succeed(H5Dwrite(dset.id(), memory_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data), what);
}

template <class T>
void writeDataset(hid_t loc, const std::string& name, const std::vector<T>& data,
                  const std::string& where, bool compress = false) {
    writeElements(loc, name, Hdf5Type<T>::file(), Hdf5Type<T>::memory(), data.size(), data.data(),
                  compress, where);
}

void writeLevels(hid_t loc, const std::string& name,
                 const std::vector<BlockingAccumulator::Level>& levels, const std::string& where) {
    std::vector<LevelRecord> records(levels.size());
    for (std::size_t k = 0; k < levels.size(); ++k)
        records[k] = {levels[k].count, levels[k].mean, levels[k].m2,
                      static_cast<std::uint8_t>(levels[k].has_pending ? 1 : 0), levels[k].pending};
    Handle file_type = levelFileType();
    Handle memory_type = levelMemoryType();
    writeElements(loc, name, file_type.id(), memory_type.id(), records.size(), records.data(),
                  false, where);
}

void writeHeader(hid_t file, std::int64_t layout) {
    writeAttribute(file, kLayoutAttribute, layout, "/");
    Handle h5md = createGroup(file, "h5md", "/h5md");
    {
        const std::string what = "cannot write attribute /h5md@version";
        const hsize_t dims[1] = {2};
        const int version[2] = {1, 1};
        Handle space(H5Screate_simple(1, dims, nullptr), H5Sclose, what);
        Handle attr(
            H5Acreate2(h5md.id(), "version", H5T_STD_I32LE, space.id(), H5P_DEFAULT, H5P_DEFAULT),
            H5Aclose, what);
        succeed(H5Awrite(attr.id(), H5T_NATIVE_INT, version), what);
    }
    Handle creator = createGroup(h5md.id(), "creator", "/h5md/creator");
    writeStringAttribute(creator.id(), "name", kCreator, "/h5md/creator");
    writeStringAttribute(creator.id(), "version", JAMSWEEP_VERSION, "/h5md/creator");
}

void writeParameters(hid_t file, const RunParameters& params) {
    // Attributes are listed by name unless their creation order is tracked.
    Handle gcpl(H5Pcreate(H5P_GROUP_CREATE), H5Pclose, "cannot create group /parameters");
    succeed(H5Pset_attr_creation_order(gcpl.id(), H5P_CRT_ORDER_TRACKED | H5P_CRT_ORDER_INDEXED),
            "cannot create group /parameters");
    // All attributes stay in the checksummed object header: past 8 of them HDF5 would move them
    // to "dense" storage, which keeps values over a few KiB without a checksum.
    succeed(H5Pset_attr_phase_change(gcpl.id(), kMaxCompactAttributes, 0),
            "cannot create group /parameters");
    Handle group = createGroup(file, "parameters", "/parameters", gcpl.id());
    for (const auto& [key, value] : params.values) {
        if (const auto* i = std::get_if<std::int64_t>(&value))
            writeAttribute(group.id(), key.c_str(), *i, "/parameters");
        else if (const auto* d = std::get_if<double>(&value))
            writeAttribute(group.id(), key.c_str(), *d, "/parameters");
        else
            writeStringAttribute(group.id(), key.c_str(), std::get<std::string>(value),
                                 "/parameters");
    }
}

void writeSeries(hid_t file, const TimeSeries& series, std::int64_t layout) {
    Handle observables = createGroup(file, "observables", "/observables");
    Handle strain = createGroup(observables.id(), "strain", "/observables/strain");
    writeDataset(strain.id(), "step", series.step, "/observables/strain/step", true);
    writeDataset(strain.id(), "value", series.strain, "/observables/strain/value", true);
    for (int o = 0; o < kObservableCount; ++o) {
        const std::string name(kObservableNames[o]);
        const std::string where = "/observables/" + name;
        Handle group = createGroup(observables.id(), name, where);
        // H5MD shares one step dataset between observables sampled together by hard links.
        succeed(H5Lcreate_hard(strain.id(), "step", group.id(), "step", H5P_DEFAULT, H5P_DEFAULT),
                "cannot link " + where + "/step");
        writeDataset(group.id(), "value", series.values[o], where + "/value", true);
    }
    if (layout < RunFile::kLayoutVersion) return;
    const std::string where = std::string("/observables/") + kNuName;
    Handle group = createGroup(observables.id(), kNuName, where);
    succeed(H5Lcreate_hard(strain.id(), "step", group.id(), "step", H5P_DEFAULT, H5P_DEFAULT),
            "cannot link " + where + "/step");
    writeDataset(group.id(), "value", series.nu, where + "/value", true);
}

void writeCheckpoint(hid_t file, const SimulationSnapshot& snap) {
    Handle group = createGroup(file, "checkpoint", "/checkpoint");
    const hid_t g = group.id();
    for (const auto& [name, member] : kParticleArrays)
        writeDataset(g, name, snap.state.*member, std::string("/checkpoint/") + name);
    writeDataset(g, "id", snap.state.id, "/checkpoint/id");
    for (const auto& [name, member] : kDispArrays)
        writeDataset(g, name, snap.*member, std::string("/checkpoint/") + name);
    for (const auto& [name, member] : kListArrays)
        writeDataset(g, name, snap.*member, std::string("/checkpoint/") + name);
    for (const auto& [name, member] : kDoubleScalars)
        writeAttribute(g, name, snap.*member, "/checkpoint");
    for (const auto& [name, member] : kCountScalars)
        writeAttribute(g, name, snap.*member, "/checkpoint");
    writeAttribute(g, kPreparationIterations, snap.preparation.iterations, "/checkpoint");
    for (const auto& [name, member] : kPreparationDoubles)
        writeAttribute(g, name, snap.preparation.*member, "/checkpoint");
    Handle stats = createGroup(g, "stats", "/checkpoint/stats");
    for (int o = 0; o < kObservableCount; ++o) {
        const std::string name(kObservableNames[o]);
        writeLevels(stats.id(), name, snap.stats[o], "/checkpoint/stats/" + name);
    }
    if (snap.sigma_pi_comoment)
        writeDataset(stats.id(), kSigmaPiName, *snap.sigma_pi_comoment,
                     std::string("/checkpoint/stats/") + kSigmaPiName);
    if (!snap.barostat) return;
    for (const auto& [name, member] : kBarostatScalars)
        writeAttribute(g, name, (*snap.barostat).*member, "/checkpoint");
    writeLevels(stats.id(), kNuName, snap.barostat->nu_stats,
                std::string("/checkpoint/stats/") + kNuName);
}

Handle fileAccess() {
    Handle fapl(H5Pcreate(H5P_FILE_ACCESS), H5Pclose, "cannot create file access properties");
    // 1.10 formats at the oldest, readable by HDF5 1.10 and later: all metadata is checksummed,
    // the chunk indexes included (1.8's B-trees are not), and files are smaller.
    succeed(H5Pset_libver_bounds(fapl.id(), H5F_LIBVER_V110, H5F_LIBVER_LATEST),
            "cannot set the format bounds");
    // Closing the file closes anything left open, so the file is complete before the rename.
    succeed(H5Pset_fclose_degree(fapl.id(), H5F_CLOSE_STRONG), "cannot set the close degree");
#if H5_VERSION_GE(1, 10, 7)
    // Writers only ever write a private temporary file and readers see complete files, so
    // HDF5's file locks protect nothing; they fail on some cluster file systems.
    succeed(H5Pset_file_locking(fapl.id(), false, true), "cannot disable file locking");
#endif
    return fapl;
}

void writeHdf5(const std::filesystem::path& file_path, const RunParameters& params,
               const TimeSeries& series, const SimulationSnapshot* checkpoint) {
    Handle fapl = fileAccess();
    Handle file(H5Fcreate(file_path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, fapl.id()), H5Fclose,
                "cannot create " + file_path.string());
    // Constant-volume files keep layout 1, which every reader knows.
    const bool barostat = !series.nu.empty() || (checkpoint != nullptr && checkpoint->barostat);
    const std::int64_t layout = barostat ? RunFile::kLayoutVersion : RunFile::kConstantVolumeLayout;
    writeHeader(file.id(), layout);
    writeParameters(file.id(), params);
    writeSeries(file.id(), series, layout);
    if (checkpoint != nullptr) writeCheckpoint(file.id(), *checkpoint);
    file.close("cannot close " + file_path.string());
}

void validateForWrite(const RunParameters& params, const TimeSeries& series) {
    for (std::size_t i = 0; i < params.values.size(); ++i) {
        const auto& [key, value] = params.values[i];
        if (key.empty()) throwInvalid("run parameters: empty key");
        if (key.size() > RunFile::kMaxParameterBytes)
            throwInvalid("run parameters: key longer than " +
                         std::to_string(RunFile::kMaxParameterBytes) + " bytes");
        for (std::size_t j = 0; j < i; ++j)
            if (params.values[j].first == key) throwInvalid("run parameters: repeated key " + key);
        // HDF5's NUL-terminated strings end at the first NUL.
        if (const auto* s = std::get_if<std::string>(&value);
            s != nullptr && s->find('\0') != std::string::npos)
            throwInvalid("run parameters: the value of " + key + " contains a NUL character");
        if (const auto* s = std::get_if<std::string>(&value);
            s != nullptr && s->size() > RunFile::kMaxParameterBytes)
            throwInvalid("run parameters: the value of " + key + " is longer than " +
                         std::to_string(RunFile::kMaxParameterBytes) + " bytes");
    }
    const std::size_t n = series.size();
    bool consistent = series.strain.size() == n;
    for (const auto& v : series.values)
        consistent = consistent && v.size() == n;
    consistent = consistent && (series.nu.empty() || series.nu.size() == n);
    if (!consistent) throw Error(ErrorCode::Internal, "time series columns differ in length");
}

[[noreturn]] void throwSystem(const std::string& what) {
    throw Failure(what + ": " + std::error_code(errno, std::generic_category()).message());
}

void syncPath(const std::filesystem::path& p, int flags, const std::string& what) {
    const int fd = ::open(p.c_str(), flags | O_CLOEXEC);
    if (fd < 0) throwSystem(what);
    if (::fsync(fd) != 0) {
        const int saved = errno;
        ::close(fd);
        errno = saved;
        throwSystem(what);
    }
    ::close(fd);
}

// ----------------------------------------------------------------------------------------- read

void requireClass(hid_t type, H5T_class_t expected, const std::string& where) {
    const H5T_class_t actual = H5Tget_class(type);
    if (actual == H5T_NO_CLASS) fail("cannot get the type of " + where);
    if (actual != expected) throw Failure(where + " has the wrong type");
}

// The length of a 1-D dataset; refuses lengths its storage cannot hold even compressed, so that
// a corrupt header does not make us allocate the machine's memory.
hsize_t datasetLength(hid_t dset, std::size_t element_size, const std::string& where) {
    Handle space(H5Dget_space(dset), H5Sclose, "cannot get the shape of " + where);
    const int rank = H5Sget_simple_extent_ndims(space.id());
    if (rank < 0) fail("cannot get the shape of " + where);
    if (rank != 1) throw Failure(where + " is not one-dimensional");
    hsize_t n = 0;
    if (H5Sget_simple_extent_dims(space.id(), &n, nullptr) < 0)
        fail("cannot get the shape of " + where);
    constexpr hsize_t kMaxRatio = 2048; // deflate compresses by 1032 at most
    const hsize_t storage = H5Dget_storage_size(dset);
    if (n > (storage + 1) * kMaxRatio / element_size)
        throw Failure(where + " is corrupt (length " + std::to_string(n) + " with " +
                      std::to_string(storage) + " bytes of storage)");
    return n;
}

template <class T>
std::vector<T> readDataset(hid_t loc, const std::string& name, const std::string& where) {
    Handle dset(H5Dopen2(loc, name.c_str(), H5P_DEFAULT), H5Dclose, "cannot open " + where);
    {
        Handle type(H5Dget_type(dset.id()), H5Tclose, "cannot get the type of " + where);
        requireClass(type.id(), Hdf5Type<T>::kClass, where);
    }
    std::vector<T> data(datasetLength(dset.id(), sizeof(T), where));
    if (!data.empty())
        succeed(
            H5Dread(dset.id(), Hdf5Type<T>::memory(), H5S_ALL, H5S_ALL, H5P_DEFAULT, data.data()),
            "cannot read " + where);
    return data;
}

std::vector<BlockingAccumulator::Level> readLevels(hid_t loc, const std::string& name,
                                                   const std::string& where) {
    Handle dset(H5Dopen2(loc, name.c_str(), H5P_DEFAULT), H5Dclose, "cannot open " + where);
    {
        Handle type(H5Dget_type(dset.id()), H5Tclose, "cannot get the type of " + where);
        requireClass(type.id(), H5T_COMPOUND, where);
        // HDF5 converts compounds member by member, by name; a missing member would be left
        // unset rather than refused.
        for (const char* member : kLevelMembers)
            if (H5Tget_member_index(type.id(), member) < 0)
                throw Failure(where + " has no member " + member);
    }
    std::vector<LevelRecord> records(datasetLength(dset.id(), kLevelFileSize, where));
    Handle memory_type = levelMemoryType();
    if (!records.empty())
        succeed(H5Dread(dset.id(), memory_type.id(), H5S_ALL, H5S_ALL, H5P_DEFAULT, records.data()),
                "cannot read " + where);
    std::vector<BlockingAccumulator::Level> levels(records.size());
    for (std::size_t k = 0; k < records.size(); ++k)
        levels[k] = {records[k].count, records[k].mean, records[k].m2, records[k].has_pending != 0,
                     records[k].pending};
    return levels;
}

Handle openAttribute(hid_t obj, const std::string& name, const std::string& where) {
    Handle attr(H5Aopen(obj, name.c_str(), H5P_DEFAULT), H5Aclose,
                "cannot open attribute " + where + "@" + name);
    Handle space(H5Aget_space(attr.id()), H5Sclose, "cannot read attribute " + where + "@" + name);
    if (H5Sget_simple_extent_npoints(space.id()) != 1)
        throw Failure("attribute " + where + "@" + name + " is not a single value");
    return attr;
}

H5T_class_t attributeClass(hid_t attr, const std::string& what) {
    Handle type(H5Aget_type(attr), H5Tclose, what);
    const H5T_class_t c = H5Tget_class(type.id());
    if (c == H5T_NO_CLASS) fail(what);
    return c;
}

template <class T>
T readAttribute(hid_t obj, const std::string& name, const std::string& where) {
    const std::string what = "cannot read attribute " + where + "@" + name;
    Handle attr = openAttribute(obj, name, where);
    if (attributeClass(attr.id(), what) != Hdf5Type<T>::kClass)
        throw Failure("attribute " + where + "@" + name + " has the wrong type");
    T value{};
    succeed(H5Aread(attr.id(), Hdf5Type<T>::memory(), &value), what);
    return value;
}

std::string readStringAttribute(hid_t obj, const std::string& name, const std::string& where) {
    const std::string what = "cannot read attribute " + where + "@" + name;
    Handle attr = openAttribute(obj, name, where);
    Handle file_type(H5Aget_type(attr.id()), H5Tclose, what);
    if (H5Tget_class(file_type.id()) != H5T_STRING)
        throw Failure("attribute " + where + "@" + name + " is not a string");
    // Read with the file's own string type: HDF5 does not convert between ASCII and UTF-8.
    Handle type(H5Tcopy(file_type.id()), H5Tclose, what);
    const htri_t variable = H5Tis_variable_str(file_type.id());
    if (variable < 0) fail(what);
    if (variable > 0) { // as other tools write them
        char* text = nullptr;
        succeed(H5Aread(attr.id(), type.id(), &text), what);
        std::string value = text != nullptr ? text : "";
        H5free_memory(text);
        return value;
    }
    // Fixed length, as written here: the bytes up to the terminating NUL.
    const std::size_t size = H5Tget_size(file_type.id());
    if (size == 0) fail(what);
    std::string value(size, '\0');
    succeed(H5Aread(attr.id(), type.id(), value.data()), what);
    value.resize(value.find('\0') == std::string::npos ? size : value.find('\0'));
    return value;
}

bool hasLink(hid_t loc, const char* name, const std::string& where) {
    const htri_t exists = H5Lexists(loc, name, H5P_DEFAULT);
    if (exists < 0) fail("cannot look up " + where);
    return exists > 0;
}

bool hasAttribute(hid_t obj, const char* name, const std::string& where) {
    const htri_t exists = H5Aexists(obj, name);
    if (exists < 0) fail("cannot look up " + where + "@" + name);
    return exists > 0;
}

Handle openGroup(hid_t loc, const char* name, const std::string& where) {
    return Handle(H5Gopen2(loc, name, H5P_DEFAULT), H5Gclose, "cannot open group " + where);
}

std::int64_t checkHeader(hid_t file) {
    const std::string not_ours = "not a jamsweep run file";
    if (!hasLink(file, "h5md", "/h5md")) throw Failure(not_ours + " (no /h5md)");
    Handle h5md = openGroup(file, "h5md", "/h5md");
    if (!hasLink(h5md.id(), "creator", "/h5md/creator"))
        throw Failure(not_ours + " (no /h5md/creator)");
    Handle creator = openGroup(h5md.id(), "creator", "/h5md/creator");
    if (!hasAttribute(creator.id(), "name", "/h5md/creator"))
        throw Failure(not_ours + " (no /h5md/creator@name)");
    const std::string name = readStringAttribute(creator.id(), "name", "/h5md/creator");
    if (name != kCreator) throw Failure(not_ours + " (written by " + name + ")");
    if (!hasAttribute(file, kLayoutAttribute, "/"))
        throw Failure(not_ours + " (no layout version)");
    const auto layout = readAttribute<std::int64_t>(file, kLayoutAttribute, "/");
    if (layout != RunFile::kLayoutVersion && layout != RunFile::kConstantVolumeLayout)
        throw Failure("unsupported run-file layout version " + std::to_string(layout));
    return layout;
}

RunParameters readParameters(hid_t file) {
    Handle group = openGroup(file, "parameters", "/parameters");
    // Collect the names first: no exception may cross HDF5's iteration.
    std::vector<std::string> names;
    const H5A_operator2_t collect = [](hid_t, const char* name, const H5A_info_t*,
                                       void* data) -> herr_t {
        try {
            static_cast<std::vector<std::string>*>(data)->emplace_back(name);
            return 0;
        } catch (...) {
            return -1;
        }
    };
    hsize_t index = 0;
    if (H5Aiterate2(group.id(), H5_INDEX_CRT_ORDER, H5_ITER_INC, &index, collect, &names) < 0) {
        // No creation order recorded (a file rewritten by another tool): order by name.
        H5Eclear2(H5E_DEFAULT);
        names.clear();
        index = 0;
        succeed(H5Aiterate2(group.id(), H5_INDEX_NAME, H5_ITER_INC, &index, collect, &names),
                "cannot list /parameters");
    }
    RunParameters params;
    params.values.reserve(names.size());
    for (const std::string& name : names) {
        const std::string what = "cannot read attribute /parameters@" + name;
        H5T_class_t type_class;
        {
            Handle attr = openAttribute(group.id(), name, "/parameters");
            type_class = attributeClass(attr.id(), what);
        }
        if (type_class == H5T_INTEGER)
            params.values.emplace_back(
                name, readAttribute<std::int64_t>(group.id(), name, "/parameters"));
        else if (type_class == H5T_FLOAT)
            params.values.emplace_back(name,
                                       readAttribute<double>(group.id(), name, "/parameters"));
        else if (type_class == H5T_STRING)
            params.values.emplace_back(name, readStringAttribute(group.id(), name, "/parameters"));
        else
            throw Failure("attribute /parameters@" + name + " has an unsupported type");
    }
    return params;
}

TimeSeries readSeries(hid_t file, std::int64_t layout) {
    Handle observables = openGroup(file, "observables", "/observables");
    TimeSeries series;
    series.step =
        readDataset<std::uint64_t>(observables.id(), "strain/step", "/observables/strain/step");
    series.strain =
        readDataset<double>(observables.id(), "strain/value", "/observables/strain/value");
    const std::size_t n = series.step.size();
    if (series.strain.size() != n)
        throw Failure("/observables/strain/value and /observables/strain/step differ in length");
    for (int o = 0; o < kObservableCount; ++o) {
        const std::string name(kObservableNames[o]);
        const std::string where = "/observables/" + name + "/value";
        series.values[o] = readDataset<double>(observables.id(), name + "/value", where);
        if (series.values[o].size() != n)
            throw Failure(where + " and /observables/strain/step differ in length");
    }
    if (layout >= RunFile::kLayoutVersion) {
        const std::string where = std::string("/observables/") + kNuName + "/value";
        series.nu = readDataset<double>(observables.id(), std::string(kNuName) + "/value", where);
        if (series.nu.size() != n)
            throw Failure(where + " and /observables/strain/step differ in length");
    }
    return series;
}

SimulationSnapshot readCheckpoint(hid_t file, std::int64_t layout) {
    Handle group = openGroup(file, "checkpoint", "/checkpoint");
    const hid_t g = group.id();
    SimulationSnapshot snap;
    for (const auto& [name, member] : kParticleArrays)
        snap.state.*member = readDataset<double>(g, name, std::string("/checkpoint/") + name);
    snap.state.id = readDataset<std::uint32_t>(g, "id", "/checkpoint/id");
    for (const auto& [name, member] : kDispArrays)
        snap.*member = readDataset<double>(g, name, std::string("/checkpoint/") + name);
    for (const auto& [name, member] : kListArrays)
        snap.*member = readDataset<std::uint32_t>(g, name, std::string("/checkpoint/") + name);
    for (const auto& [name, member] : kDoubleScalars)
        snap.*member = readAttribute<double>(g, name, "/checkpoint");
    for (const auto& [name, member] : kCountScalars)
        snap.*member = readAttribute<std::uint64_t>(g, name, "/checkpoint");
    snap.preparation.iterations = readAttribute<int>(g, kPreparationIterations, "/checkpoint");
    for (const auto& [name, member] : kPreparationDoubles)
        snap.preparation.*member = readAttribute<double>(g, name, "/checkpoint");
    Handle stats = openGroup(g, "stats", "/checkpoint/stats");
    for (int o = 0; o < kObservableCount; ++o) {
        const std::string name(kObservableNames[o]);
        snap.stats[o] = readLevels(stats.id(), name, "/checkpoint/stats/" + name);
    }
    const std::string sigma_pi_where = std::string("/checkpoint/stats/") + kSigmaPiName;
    if (hasLink(stats.id(), kSigmaPiName, sigma_pi_where))
        snap.sigma_pi_comoment = readDataset<double>(stats.id(), kSigmaPiName, sigma_pi_where);
    if (layout >= RunFile::kLayoutVersion) {
        BarostatSnapshot b;
        for (const auto& [name, member] : kBarostatScalars)
            b.*member = readAttribute<double>(g, name, "/checkpoint");
        b.nu_stats = readLevels(stats.id(), kNuName, std::string("/checkpoint/stats/") + kNuName);
        snap.barostat = std::move(b);
    }
    // The engine checks the sizes against its task; here only that the arrays agree.
    const std::size_t n = snap.state.size();
    if (snap.state.id.size() != n)
        throw Failure("/checkpoint/id and /checkpoint/x differ in length");
    for (const auto& [name, member] : kParticleArrays)
        if ((snap.state.*member).size() != n)
            throw Failure(std::string("/checkpoint/") + name +
                          " and /checkpoint/x differ in length");
    for (const auto& [name, member] : kDispArrays)
        if ((snap.*member).size() != n)
            throw Failure(std::string("/checkpoint/") + name +
                          " and /checkpoint/x differ in length");
    return snap;
}

// Opens an existing file read-only, refusing one that is not HDF5.
Handle openForReading(const std::filesystem::path& file_path) {
#if H5_VERSION_GE(1, 12, 0)
    const htri_t is_hdf5 = H5Fis_accessible(file_path.c_str(), H5P_DEFAULT);
#else
    const htri_t is_hdf5 = H5Fis_hdf5(file_path.c_str());
#endif
    if (is_hdf5 < 0) fail("cannot open");
    if (is_hdf5 == 0) throw Failure("not an HDF5 file");
    Handle fapl = fileAccess();
    return Handle(H5Fopen(file_path.c_str(), H5F_ACC_RDONLY, fapl.id()), H5Fclose,
                  "cannot open as HDF5");
}

RunFileContents readHdf5(const std::filesystem::path& file_path) {
    Handle file = openForReading(file_path);
    const std::int64_t layout = checkHeader(file.id());
    RunFileContents contents;
    contents.parameters = readParameters(file.id());
    contents.series = readSeries(file.id(), layout);
    if (hasLink(file.id(), "checkpoint", "/checkpoint"))
        contents.checkpoint = readCheckpoint(file.id(), layout);
    file.close("cannot close");
    return contents;
}

RunFileProgress readProgressHdf5(const std::filesystem::path& file_path) {
    Handle file = openForReading(file_path);
    checkHeader(file.id());
    RunFileProgress progress;
    const RunParameters params = readParameters(file.id());
    if (const AttributeValue* key = params.find("task_key"))
        if (const auto* text = std::get_if<std::string>(key)) progress.task_key = *text;
    if (hasLink(file.id(), "checkpoint", "/checkpoint")) {
        Handle group = openGroup(file.id(), "checkpoint", "/checkpoint");
        progress.checkpoint_step = readAttribute<std::uint64_t>(group.id(), "step", "/checkpoint");
    }
    file.close("cannot close");
    return progress;
}

} // namespace

void RunFile::write(const std::filesystem::path& path, const RunParameters& params,
                    const TimeSeries& series, const SimulationSnapshot* checkpoint) {
    validateForWrite(params, series);
    std::filesystem::path temporary = path;
    temporary += ".tmp." + std::to_string(::getpid());
    std::filesystem::path directory = path.parent_path();
    if (directory.empty()) directory = ".";
    try {
        std::error_code ec;
        std::filesystem::create_directories(directory, ec);
        if (ec)
            throw Failure("cannot create directory " + directory.string() + ": " + ec.message());
        {
            const std::lock_guard lock(hdf5Mutex());
            const QuietHdf5Errors quiet; // errors are reported as Error
            writeHdf5(temporary, params, series, checkpoint);
        }
        // Data on disk before the rename, so the name never points at a partial file.
        syncPath(temporary, O_RDONLY, "cannot sync " + temporary.string());
        if (::rename(temporary.c_str(), path.c_str()) != 0)
            throwSystem("cannot rename " + temporary.string() + " over it");
    } catch (const Failure& f) {
        std::error_code ignored;
        std::filesystem::remove(temporary, ignored);
        throw Error(ErrorCode::Storage, path.string() + ": " + f.what());
    } catch (...) {
        std::error_code ignored;
        std::filesystem::remove(temporary, ignored);
        throw;
    }
    try {
        // Makes the rename itself durable.
        syncPath(directory, O_RDONLY | O_DIRECTORY, "written, but cannot sync its directory");
    } catch (const Failure& f) {
        throw Error(ErrorCode::Storage, path.string() + ": " + f.what());
    }
}

namespace {

// Checks that path is a regular file, then runs read(path) under the HDF5 lock, reporting
// failures as Error(Storage, "<path>: <reason>").
template <class Read>
auto readLocked(const std::filesystem::path& path, Read read) {
    std::error_code ec;
    const auto status = std::filesystem::status(path, ec);
    if (status.type() == std::filesystem::file_type::not_found)
        throw Error(ErrorCode::Storage, path.string() + ": no such file");
    if (ec) throw Error(ErrorCode::Storage, path.string() + ": " + ec.message());
    if (status.type() != std::filesystem::file_type::regular)
        throw Error(ErrorCode::Storage, path.string() + ": not a regular file");
    try {
        const std::lock_guard lock(hdf5Mutex());
        const QuietHdf5Errors quiet;
        return read(path);
    } catch (const Failure& f) {
        throw Error(ErrorCode::Storage, path.string() + ": " + f.what());
    }
}

} // namespace

RunFileProgress RunFile::readProgress(const std::filesystem::path& path) {
    return readLocked(path, readProgressHdf5);
}

RunFileContents RunFile::read(const std::filesystem::path& path) {
    return readLocked(path, readHdf5);
}

} // namespace jamsweep
