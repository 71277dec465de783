// Run files: bitwise round trips of a real run's checkpoint, exact resume through a file, the
// documented layout, atomic replacement, and refusal of missing, foreign and damaged files.
#include <gtest/gtest.h>
#include <hdf5.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <string>
#include <vector>

#include "engine/Error.hpp"
#include "engine/Simulation.hpp"
#include "store/RunFile.hpp"

using namespace jamsweep;
namespace fs = std::filesystem;

namespace {

template <class T>
bool sameBits(const T& a, const T& b) {
    return std::memcmp(&a, &b, sizeof(T)) == 0;
}

template <class T>
bool sameBits(const std::vector<T>& a, const std::vector<T>& b) {
    return a.size() == b.size() &&
           (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(T)) == 0);
}

bool sameLevels(const std::vector<BlockingAccumulator::Level>& a,
                const std::vector<BlockingAccumulator::Level>& b) {
    if (a.size() != b.size()) return false;
    for (std::size_t k = 0; k < a.size(); ++k)
        if (!sameBits(a[k].count, b[k].count) || !sameBits(a[k].mean, b[k].mean) ||
            !sameBits(a[k].m2, b[k].m2) || a[k].has_pending != b[k].has_pending ||
            !sameBits(a[k].pending, b[k].pending))
            return false;
    return true;
}

// Names every field that differs, so that a failure says which one the file lost.
::testing::AssertionResult sameSnapshot(const SimulationSnapshot& a, const SimulationSnapshot& b) {
    std::string differ;
    const auto check = [&](bool same, const char* name) {
        if (!same) differ += std::string(" ") + name;
    };
    check(sameBits(a.state.x, b.state.x), "x");
    check(sameBits(a.state.y, b.state.y), "y");
    check(sameBits(a.state.z, b.state.z), "z");
    check(sameBits(a.state.vx, b.state.vx), "vx");
    check(sameBits(a.state.vy, b.state.vy), "vy");
    check(sameBits(a.state.vz, b.state.vz), "vz");
    check(sameBits(a.state.fx, b.state.fx), "fx");
    check(sameBits(a.state.fy, b.state.fy), "fy");
    check(sameBits(a.state.fz, b.state.fz), "fz");
    check(sameBits(a.state.radius, b.state.radius), "radius");
    check(sameBits(a.state.id, b.state.id), "id");
    check(sameBits(a.lx, b.lx), "lx");
    check(sameBits(a.ly, b.ly), "ly");
    check(sameBits(a.lz, b.lz), "lz");
    check(sameBits(a.offset, b.offset), "offset");
    check(sameBits(a.step, b.step), "step");
    check(sameBits(a.disp_x, b.disp_x), "disp_x");
    check(sameBits(a.disp_y, b.disp_y), "disp_y");
    check(sameBits(a.disp_z, b.disp_z), "disp_z");
    check(sameBits(a.since_build, b.since_build), "since_build");
    check(sameBits(a.list_start, b.list_start), "list_start");
    check(sameBits(a.list_neighbours, b.list_neighbours), "list_neighbours");
    check(sameBits(a.list_image_pairs, b.list_image_pairs), "list_image_pairs");
    check(sameBits(a.list_offset_at_build, b.list_offset_at_build), "list_offset_at_build");
    check(sameBits(a.list_builds, b.list_builds), "list_builds");
    for (int o = 0; o < kObservableCount; ++o)
        check(sameLevels(a.stats[o], b.stats[o]), kObservableNames[o].data());
    check(a.sigma_pi_comoment.has_value() == b.sigma_pi_comoment.has_value(), "sigma_pi_comoment");
    if (a.sigma_pi_comoment && b.sigma_pi_comoment)
        check(sameBits(*a.sigma_pi_comoment, *b.sigma_pi_comoment), "sigma_pi_comoment");
    check(sameBits(a.preparation.iterations, b.preparation.iterations), "preparation.iterations");
    check(sameBits(a.preparation.max_force, b.preparation.max_force), "preparation.max_force");
    check(sameBits(a.preparation.max_overlap, b.preparation.max_overlap),
          "preparation.max_overlap");
    check(sameBits(a.preparation_s, b.preparation_s), "preparation_s");
    check(sameBits(a.stepping_s, b.stepping_s), "stepping_s");
    check(a.barostat.has_value() == b.barostat.has_value(), "barostat");
    if (a.barostat && b.barostat) {
        check(sameBits(a.barostat->rate, b.barostat->rate), "barostat.rate");
        check(sameBits(a.barostat->lz_at_build, b.barostat->lz_at_build), "barostat.lz_at_build");
        check(sameBits(a.barostat->dilation, b.barostat->dilation), "barostat.dilation");
        check(sameLevels(a.barostat->nu_stats, b.barostat->nu_stats), "barostat.nu_stats");
    }
    if (differ.empty()) return ::testing::AssertionSuccess();
    return ::testing::AssertionFailure() << "fields differ:" << differ;
}

::testing::AssertionResult sameSeries(const TimeSeries& a, const TimeSeries& b) {
    if (!sameBits(a.step, b.step)) return ::testing::AssertionFailure() << "step differs";
    if (!sameBits(a.strain, b.strain)) return ::testing::AssertionFailure() << "strain differs";
    for (int o = 0; o < kObservableCount; ++o)
        if (!sameBits(a.values[o], b.values[o]))
            return ::testing::AssertionFailure() << kObservableNames[o] << " differs";
    if (!sameBits(a.nu, b.nu)) return ::testing::AssertionFailure() << "nu differs";
    return ::testing::AssertionSuccess();
}

::testing::AssertionResult sameParameters(const RunParameters& a, const RunParameters& b) {
    if (a.values.size() != b.values.size())
        return ::testing::AssertionFailure() << a.values.size() << " vs " << b.values.size();
    for (std::size_t i = 0; i < a.values.size(); ++i) {
        const auto& [ka, va] = a.values[i];
        const auto& [kb, vb] = b.values[i];
        if (ka != kb)
            return ::testing::AssertionFailure() << "key " << i << ": " << ka << " vs " << kb;
        if (va.index() != vb.index())
            return ::testing::AssertionFailure() << ka << ": type differs";
        bool same = true;
        if (const auto* i64 = std::get_if<std::int64_t>(&va)) same = *i64 == std::get<0>(vb);
        if (const auto* d = std::get_if<double>(&va)) same = sameBits(*d, std::get<1>(vb));
        if (const auto* s = std::get_if<std::string>(&va)) same = *s == std::get<2>(vb);
        if (!same) return ::testing::AssertionFailure() << ka << ": value differs";
    }
    return ::testing::AssertionSuccess();
}

SimulationConfig realConfig() {
    SimulationConfig c;
    c.n = 256;
    c.nu = 0.62;
    c.shear_rate = 0.02;
    c.equilibrate_strain = 0.2;
    c.production_strain = 1.0;
    return c;
}

// One real run, stopped in the middle of production, and the same run uninterrupted.
struct EngineRun {
    SimulationConfig config = realConfig();
    TimeSeries series; // samples up to the snapshot
    SimulationSnapshot snapshot;
    TimeSeries whole_series; // samples of the uninterrupted run
    SimulationResult whole;
};

const EngineRun& engineRun() {
    static const EngineRun run = [] {
        EngineRun r;
        Simulation sim(r.config);
        const std::uint64_t production = sim.totalSteps() - sim.equilibrationStepCount();
        sim.advance(sim.equilibrationStepCount() + production / 2 + 13,
                    [&](const Sample& s, Phase) { r.series.append(s); });
        r.snapshot = sim.snapshot();
        Simulation whole(r.config);
        r.whole = whole.run([&](const Sample& s, Phase) { r.whole_series.append(s); });
        return r;
    }();
    return run;
}

RunParameters someParameters() {
    RunParameters p;
    p.set("task_key", std::string("linear/n256/nu0.62/gamma0.02/seed1"));
    p.set("hash", std::string("5f2c9e0b7a41d3c8"));
    p.set("law", std::string("linear"));
    p.set("n", std::int64_t{256});
    p.set("nu", 0.62);
    p.set("gamma", 0.02);
    return p;
}

std::string fileBytes(const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

std::vector<std::string> directoryEntries(const fs::path& dir) {
    std::vector<std::string> names;
    for (const auto& entry : fs::directory_iterator(dir))
        names.push_back(entry.path().filename());
    std::sort(names.begin(), names.end());
    return names;
}

// read() must throw Error(Storage) naming the file and the reason.
void expectStorageError(const fs::path& p, const std::string& reason) {
    try {
        RunFile::read(p);
        ADD_FAILURE() << "read " << p << " without an error";
    } catch (const Error& e) {
        EXPECT_EQ(e.code(), ErrorCode::Storage) << e.what();
        EXPECT_NE(std::string(e.what()).find(p.string()), std::string::npos) << e.what();
        EXPECT_NE(std::string(e.what()).find(reason), std::string::npos) << e.what();
    }
}

class RunFileTest : public ::testing::Test {
protected:
    void SetUp() override {
        const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
        m_dir = fs::path(::testing::TempDir()) /
                ("jamsweep_runfile_" + std::to_string(::getpid()) + "_" + info->name());
        fs::remove_all(m_dir);
        fs::create_directories(m_dir);
    }
    void TearDown() override {
        // No file was left open, on the error paths too.
        EXPECT_EQ(H5Fget_obj_count(H5F_OBJ_ALL, H5F_OBJ_ALL), 0);
        fs::remove_all(m_dir);
    }

    fs::path m_dir;
};

} // namespace

TEST_F(RunFileTest, RealSnapshotRoundTripsBitwise) {
    const EngineRun& run = engineRun();
    // The snapshot is mid-production, so every part of it carries data.
    ASSERT_GT(run.series.size(), 10u);
    ASSERT_EQ(run.snapshot.state.size(), 256u);
    ASSERT_GT(run.snapshot.list_neighbours.size(), 0u);
    ASSERT_GT(run.snapshot.list_builds, 0u);
    ASSERT_GT(run.snapshot.since_build, 0.0); // not a rebuild step: the displacements are nonzero
    for (int o = 0; o < kObservableCount; ++o)
        ASSERT_GT(run.snapshot.stats[o].size(), 2u);
    ASSERT_TRUE(run.snapshot.sigma_pi_comoment.has_value());
    ASSERT_EQ(run.snapshot.sigma_pi_comoment->size(), run.snapshot.stats[kSigma].size());
    ASSERT_GT(run.snapshot.preparation.iterations, 0);

    const fs::path path = m_dir / "run.h5";
    RunFile::write(path, someParameters(), run.series, &run.snapshot);
    const RunFileContents back = RunFile::read(path);
    ASSERT_TRUE(back.checkpoint.has_value());
    EXPECT_TRUE(sameSnapshot(*back.checkpoint, run.snapshot));
    EXPECT_TRUE(sameSeries(back.series, run.series));
    EXPECT_TRUE(sameParameters(back.parameters, someParameters()));
}

// The basis of exact resume: the checkpoint read back continues as the run that never stopped.
TEST_F(RunFileTest, ContinuingFromTheFileIsBitwiseTheUninterruptedRun) {
    const EngineRun& run = engineRun();
    const fs::path path = m_dir / "run.h5";
    RunFile::write(path, someParameters(), run.series, &run.snapshot);
    RunFileContents back = RunFile::read(path);
    ASSERT_TRUE(back.checkpoint.has_value());

    Simulation continued(run.config, *back.checkpoint);
    const SimulationResult result =
        continued.run([&](const Sample& s, Phase) { back.series.append(s); });
    EXPECT_EQ(result.steps, run.whole.steps);
    for (int o = 0; o < kObservableCount; ++o) {
        const Estimate& a = result.estimates[o];
        const Estimate& b = run.whole.estimates[o];
        EXPECT_TRUE(sameBits(a.mean, b.mean)) << kObservableNames[o];
        EXPECT_TRUE(sameBits(a.error, b.error)) << kObservableNames[o];
        EXPECT_TRUE(sameBits(a.effective_samples, b.effective_samples)) << kObservableNames[o];
        EXPECT_EQ(a.samples, b.samples) << kObservableNames[o];
        EXPECT_EQ(a.converged, b.converged) << kObservableNames[o];
    }
    ASSERT_TRUE(std::isfinite(run.whole.sigma_pi_correlation));
    EXPECT_TRUE(sameBits(result.sigma_pi_correlation, run.whole.sigma_pi_correlation));
    // The samples before the checkpoint (from the file) and after it make up the whole series.
    EXPECT_TRUE(sameSeries(back.series, run.whole_series));
}

// A checkpoint written before the Sigma-Pi co-moments were kept reads back without them; the run
// continues, with its correlation unknown.
TEST_F(RunFileTest, ACheckpointWithoutTheSigmaPiCoMomentsReadsBackWithoutThem) {
    const EngineRun& run = engineRun();
    SimulationSnapshot old = run.snapshot;
    old.sigma_pi_comoment.reset();
    const fs::path path = m_dir / "run.h5";
    RunFile::write(path, someParameters(), run.series, &old);
    {
        const hid_t file = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
        ASSERT_GE(file, 0);
        EXPECT_EQ(H5Lexists(file, "checkpoint/stats/sigma_pi_comoment", H5P_DEFAULT), 0);
        H5Fclose(file);
    }
    const RunFileContents back = RunFile::read(path);
    ASSERT_TRUE(back.checkpoint.has_value());
    EXPECT_FALSE(back.checkpoint->sigma_pi_comoment.has_value());
    EXPECT_TRUE(sameSnapshot(*back.checkpoint, old));
    Simulation continued(run.config, *back.checkpoint);
    const SimulationResult result = continued.run();
    EXPECT_TRUE(std::isnan(result.sigma_pi_correlation));
    EXPECT_TRUE(sameBits(result[kSigma].error, run.whole[kSigma].error));
}

TEST_F(RunFileTest, AFileWithoutCheckpointHasNone) {
    const EngineRun& run = engineRun();
    const fs::path path = m_dir / "done.h5";
    RunFile::write(path, someParameters(), run.series, nullptr);
    const RunFileContents back = RunFile::read(path);
    EXPECT_FALSE(back.checkpoint.has_value());
    EXPECT_TRUE(sameSeries(back.series, run.series));
    EXPECT_TRUE(sameParameters(back.parameters, someParameters()));
    const RunFileProgress progress = RunFile::readProgress(path);
    EXPECT_EQ(progress.task_key, "linear/n256/nu0.62/gamma0.02/seed1");
    EXPECT_FALSE(progress.checkpoint_step.has_value());
}

TEST_F(RunFileTest, ProgressReadsTheCheckpointStepAndRefusesWhatReadRefuses) {
    const EngineRun& run = engineRun();
    const fs::path path = m_dir / "run.h5";
    RunFile::write(path, someParameters(), run.series, &run.snapshot);
    const RunFileProgress progress = RunFile::readProgress(path);
    ASSERT_TRUE(progress.checkpoint_step.has_value());
    EXPECT_EQ(*progress.checkpoint_step, run.snapshot.step);
    EXPECT_THROW(RunFile::readProgress(m_dir / "missing.h5"), Error);
    std::ofstream(m_dir / "text.h5") << "not hdf5";
    EXPECT_THROW(RunFile::readProgress(m_dir / "text.h5"), Error);
}

TEST_F(RunFileTest, ParametersOfAllThreeTypesRoundTripInOrder) {
    RunParameters p;
    // Not in alphabetical order, to show that the order is the written one.
    p.set("zeta", std::string("first"));
    p.set("n", std::int64_t{256});
    p.set("int_min", std::numeric_limits<std::int64_t>::min());
    p.set("int_max", std::numeric_limits<std::int64_t>::max());
    p.set("nu", 0.62);
    p.set("negative_zero", -0.0);
    p.set("denormal", std::numeric_limits<double>::denorm_min());
    p.set("infinity", -std::numeric_limits<double>::infinity());
    p.set("nan", std::numeric_limits<double>::quiet_NaN());
    p.set("empty", std::string());
    p.set("unicode", std::string("\u03bd = 0.62, \u0393 = 2\u00b710\u207b\u00b2"));
    p.set("longest", std::string(RunFile::kMaxParameterBytes, 'x'));
    p.set("alpha", std::int64_t{-1});
    const fs::path path = m_dir / "params.h5";
    RunFile::write(path, p, TimeSeries{}, nullptr);
    const RunFileContents back = RunFile::read(path);
    EXPECT_TRUE(sameParameters(back.parameters, p));
    ASSERT_NE(back.parameters.find("n"), nullptr);
    EXPECT_EQ(std::get<std::int64_t>(*back.parameters.find("n")), 256);
}

TEST_F(RunFileTest, EmptySeriesAndEmptyArraysRoundTrip) {
    SimulationSnapshot snap; // every vector empty, every stats level list empty
    snap.lx = 1.5, snap.step = 42, snap.stepping_s = 0.25;
    snap.stats[kPressure] = {{3, 0.5, 0.125, true, -2.0}};
    const fs::path path = m_dir / "empty.h5";
    RunFile::write(path, RunParameters{}, TimeSeries{}, &snap);
    const RunFileContents back = RunFile::read(path);
    EXPECT_TRUE(back.parameters.values.empty());
    EXPECT_EQ(back.series.size(), 0u);
    ASSERT_TRUE(back.checkpoint.has_value());
    EXPECT_TRUE(sameSnapshot(*back.checkpoint, snap));
}

// The layout of docs/runfile.md, checked through HDF5 itself.
TEST_F(RunFileTest, LayoutFollowsTheDocumentation) {
    const EngineRun& run = engineRun();
    const fs::path path = m_dir / "run.h5";
    RunFile::write(path, someParameters(), run.series, &run.snapshot);
    const hid_t file = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
    ASSERT_GE(file, 0);
    std::vector<std::string> links = {"h5md",
                                      "h5md/creator",
                                      "parameters",
                                      "observables",
                                      "observables/strain",
                                      "observables/strain/step",
                                      "observables/strain/value",
                                      "checkpoint",
                                      "checkpoint/stats"};
    for (const char* name :
         {"x", "y", "z", "vx", "vy", "vz", "fx", "fy", "fz", "radius", "disp_x", "disp_y", "disp_z",
          "list_start", "list_neighbours", "list_image_pairs"})
        links.push_back(std::string("checkpoint/") + name);
    for (std::string_view name : kObservableNames) {
        links.push_back("observables/" + std::string(name));
        links.push_back("observables/" + std::string(name) + "/step");
        links.push_back("observables/" + std::string(name) + "/value");
        links.push_back("checkpoint/stats/" + std::string(name));
    }
    links.push_back("checkpoint/stats/sigma_pi_comoment");
    for (const std::string& link : links)
        EXPECT_GT(H5Lexists(file, link.c_str(), H5P_DEFAULT), 0) << link;
    EXPECT_GT(H5Aexists_by_name(file, "h5md", "version", H5P_DEFAULT), 0);
    EXPECT_GT(H5Aexists_by_name(file, "h5md/creator", "name", H5P_DEFAULT), 0);
    EXPECT_GT(H5Aexists_by_name(file, "parameters", "task_key", H5P_DEFAULT), 0);
    for (const char* name : {"lx", "ly", "lz", "offset", "step", "since_build", "list_builds",
                             "preparation_iterations", "preparation_max_force",
                             "preparation_max_overlap", "preparation_s", "stepping_s"})
        EXPECT_GT(H5Aexists_by_name(file, "checkpoint", name, H5P_DEFAULT), 0) << name;
    // Doubles are IEEE little-endian binary64, the step is an unsigned 64-bit integer.
    const hid_t value = H5Dopen2(file, "observables/sigma/value", H5P_DEFAULT);
    const hid_t value_type = H5Dget_type(value);
    EXPECT_GT(H5Tequal(value_type, H5T_IEEE_F64LE), 0);
    const hid_t step = H5Dopen2(file, "observables/sigma/step", H5P_DEFAULT);
    const hid_t step_type = H5Dget_type(step);
    EXPECT_GT(H5Tequal(step_type, H5T_STD_U64LE), 0);
    H5Tclose(step_type), H5Dclose(step), H5Tclose(value_type), H5Dclose(value);
    EXPECT_GE(H5Fclose(file), 0);
}

TEST_F(RunFileTest, AMissingFileIsAStorageError) {
    const fs::path path = m_dir / "missing.h5";
    expectStorageError(path, "no such file");
    EXPECT_FALSE(fs::exists(path));
}

TEST_F(RunFileTest, AFileThatIsNotHdf5IsAStorageErrorAndUntouched) {
    const fs::path path = m_dir / "garbage.h5";
    std::ofstream(path) << "this is not an HDF5 file\n" << std::string(4096, '#');
    const std::string before = fileBytes(path);
    expectStorageError(path, "not an HDF5 file");
    EXPECT_EQ(fileBytes(path), before);
}

// The store silences HDF5's error printing only while it calls HDF5: a handler the process set
// is neither called for the store's failures nor replaced by them.
namespace {
herr_t countingHandler(hid_t, void* calls) {
    ++*static_cast<int*>(calls);
    return 0;
}

// The test's handler while it lives, the earlier one back however the test ends.
class CountingHdf5Handler {
public:
    CountingHdf5Handler() {
        H5Eget_auto2(H5E_DEFAULT, &m_before_function, &m_before_data);
        H5Eset_auto2(H5E_DEFAULT, countingHandler, &m_calls);
    }
    ~CountingHdf5Handler() { H5Eset_auto2(H5E_DEFAULT, m_before_function, m_before_data); }
    CountingHdf5Handler(const CountingHdf5Handler&) = delete;
    CountingHdf5Handler& operator=(const CountingHdf5Handler&) = delete;
    int calls() const { return m_calls; }
    const void* data() const { return &m_calls; }

private:
    H5E_auto2_t m_before_function = nullptr;
    void* m_before_data = nullptr;
    int m_calls = 0;
};
} // namespace

TEST_F(RunFileTest, TheProcesssHdf5ErrorHandlerIsKeptAndNotCalled) {
    const CountingHdf5Handler handler;
    const fs::path path = m_dir / "garbage-handler.h5";
    std::ofstream(path) << "this is not an HDF5 file\n" << std::string(4096, '#');
    expectStorageError(path, "not an HDF5 file");
    // A write whose H5Fcreate fails: a directory where its temporary file would go.
    const fs::path blocked = m_dir / "blocked.h5";
    fs::create_directory(m_dir / ("blocked.h5.tmp." + std::to_string(::getpid())));
    try {
        RunFile::write(blocked, someParameters(), TimeSeries{}, nullptr);
        ADD_FAILURE() << "written over a directory";
    } catch (const Error& e) {
        EXPECT_EQ(e.code(), ErrorCode::Storage) << e.what();
        EXPECT_NE(std::string(e.what()).find("blocked.h5: cannot create"), std::string::npos)
            << e.what(); // HDF5's H5Fcreate, not a check before it
    }
    EXPECT_FALSE(fs::exists(blocked));
    EXPECT_EQ(handler.calls(), 0) << "the store's own failures are not printed";
    H5E_auto2_t function = nullptr;
    void* data = nullptr;
    H5Eget_auto2(H5E_DEFAULT, &function, &data);
    EXPECT_EQ(function, &countingHandler) << "the process's handler is back";
    EXPECT_EQ(data, handler.data());
    // And it is HDF5's handler indeed: a failure outside the store reaches it.
    EXPECT_LT(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), 0);
    EXPECT_GT(handler.calls(), 0);
}

TEST_F(RunFileTest, ATruncatedFileIsAStorageErrorAndUntouched) {
    const EngineRun& run = engineRun();
    const fs::path whole = m_dir / "whole.h5";
    RunFile::write(whole, someParameters(), run.series, &run.snapshot);
    const auto size = fs::file_size(whole);
    for (const std::uintmax_t length : {size - 1, size / 2, std::uintmax_t{600}}) {
        const fs::path path = m_dir / ("truncated_" + std::to_string(length) + ".h5");
        fs::copy_file(whole, path);
        fs::resize_file(path, length);
        const std::string before = fileBytes(path);
        expectStorageError(path, "truncated");
        EXPECT_EQ(fileBytes(path), before) << length;
    }
}

// One flipped bit in the particle positions: resuming from it would silently change the run.
TEST_F(RunFileTest, ADamagedCheckpointIsAStorageErrorAndUntouched) {
    const EngineRun& run = engineRun();
    const fs::path path = m_dir / "damaged.h5";
    RunFile::write(path, someParameters(), run.series, &run.snapshot);
    std::string bytes = fileBytes(path);
    const std::string positions(reinterpret_cast<const char*>(run.snapshot.state.x.data()),
                                16 * sizeof(double));
    const std::size_t at = bytes.find(positions);
    ASSERT_NE(at, std::string::npos) << "the positions are not stored verbatim";
    bytes[at + 8 * sizeof(double) + 3] ^= 0x10;
    std::ofstream(path, std::ios::binary | std::ios::trunc) << bytes;
    expectStorageError(path, "/checkpoint/x");
    EXPECT_EQ(fileBytes(path), bytes);
}

TEST_F(RunFileTest, AnotherHdf5FileIsNotARunFile) {
    const fs::path path = m_dir / "foreign.h5";
    const hid_t file = H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
    ASSERT_GE(file, 0);
    const hid_t group = H5Gcreate2(file, "particles", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    H5Gclose(group);
    H5Fclose(file);
    const std::string before = fileBytes(path);
    expectStorageError(path, "not a jamsweep run file");
    EXPECT_EQ(fileBytes(path), before);
}

TEST_F(RunFileTest, AnOverwriteIsCompleteAndLeavesNoTemporaryFile) {
    const EngineRun& run = engineRun();
    const fs::path dir = m_dir / "runs" / "linear"; // created by write()
    const fs::path path = dir / "task.h5";
    RunFile::write(path, someParameters(), run.series, &run.snapshot);
    RunParameters other;
    other.set("task_key", std::string("other"));
    TimeSeries shorter = run.series;
    shorter.truncate(3);
    RunFile::write(path, other, shorter, nullptr);
    const RunFileContents back = RunFile::read(path);
    EXPECT_TRUE(sameParameters(back.parameters, other));
    EXPECT_TRUE(sameSeries(back.series, shorter));
    EXPECT_FALSE(back.checkpoint.has_value());
    EXPECT_EQ(directoryEntries(dir), std::vector<std::string>{"task.h5"});
}

TEST_F(RunFileTest, AFailedWriteKeepsTheOldFileAndLeavesNoTemporaryFile) {
    const EngineRun& run = engineRun();
    const fs::path path = m_dir / "task.h5";
    RunFile::write(path, someParameters(), run.series, &run.snapshot);
    const std::string before = fileBytes(path);

    // Parameters that cannot be stored faithfully are refused before anything is written.
    std::vector<RunParameters> refused(4, someParameters());
    refused[0].values.emplace_back("n", std::int64_t{512});
    refused[1].values.emplace_back("", std::int64_t{1});
    refused[2].values.emplace_back("note", std::string("a\0b", 3));
    refused[3].values.emplace_back("note", std::string(RunFile::kMaxParameterBytes + 1, 'x'));
    for (std::size_t i = 0; i < refused.size(); ++i) {
        try {
            RunFile::write(path, refused[i], run.series, nullptr);
            ADD_FAILURE() << "parameter set " << i << " was written";
        } catch (const Error& e) {
            EXPECT_EQ(e.code(), ErrorCode::InvalidInput) << e.what();
        }
    }
    EXPECT_EQ(fileBytes(path), before);
    EXPECT_EQ(directoryEntries(m_dir), std::vector<std::string>{"task.h5"});

    // The rename fails when a directory is in the way; the temporary file goes with it.
    const fs::path blocked = m_dir / "blocked.h5";
    fs::create_directory(blocked);
    try {
        RunFile::write(blocked, someParameters(), run.series, &run.snapshot);
        ADD_FAILURE() << "wrote over a directory";
    } catch (const Error& e) {
        EXPECT_EQ(e.code(), ErrorCode::Storage) << e.what();
        EXPECT_NE(std::string(e.what()).find(blocked.string()), std::string::npos) << e.what();
    }
    EXPECT_EQ(directoryEntries(m_dir), (std::vector<std::string>{"blocked.h5", "task.h5"}));
}

TEST(TimeSeries, TruncateKeepsTheFirstSamples) {
    TimeSeries series;
    for (std::uint64_t i = 0; i < 5; ++i) {
        Sample s;
        s.step = 10 * i;
        s.strain = 0.1 * static_cast<double>(i);
        for (int o = 0; o < kObservableCount; ++o)
            s.values[o] = static_cast<double>(i * 100 + o);
        series.append(s);
    }
    ASSERT_EQ(series.size(), 5u);
    series.truncate(3);
    ASSERT_EQ(series.size(), 3u);
    EXPECT_EQ(series.strain.size(), 3u);
    for (int o = 0; o < kObservableCount; ++o)
        EXPECT_EQ(series.values[o].size(), 3u);
    const Sample last = series.sample(2);
    EXPECT_EQ(last.step, 20u);
    EXPECT_EQ(last.strain, 0.1 * 2.0);
    EXPECT_EQ(last.values[kTemperature], static_cast<double>(200 + kTemperature));
    series.truncate(10); // more than there are: nothing changes
    EXPECT_EQ(series.size(), 3u);
    series.truncate(0);
    EXPECT_EQ(series.size(), 0u);
    for (int o = 0; o < kObservableCount; ++o)
        EXPECT_TRUE(series.values[o].empty());
}

namespace {

std::int64_t layoutVersion(const fs::path& p) {
    const hid_t file = H5Fopen(p.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
    const hid_t attr = H5Aopen(file, "jamsweep_run_file", H5P_DEFAULT);
    std::int64_t v = -1;
    H5Aread(attr, H5T_NATIVE_INT64, &v);
    H5Aclose(attr);
    H5Fclose(file);
    return v;
}

} // namespace

// A constant-pressure checkpoint carries the barostat's state and the nu series (layout 2) and
// resumes bit for bit; constant-volume files stay layout 1, which older builds read.
TEST_F(RunFileTest, ConstantPressureFilesCarryTheBarostatAndResumeBitwise) {
    SimulationConfig c = realConfig();
    c.ensemble = Ensemble::ConstantPressure;
    c.pi_target = 0.01;
    TimeSeries series, whole_series;
    Simulation sim(c);
    sim.advance(sim.equilibrationStepCount() + 1001,
                [&](const Sample& s, Phase) { series.append(s); });
    const SimulationSnapshot snap = sim.snapshot();
    ASSERT_TRUE(snap.barostat.has_value());
    ASSERT_GT(snap.barostat->nu_stats.size(), 2u);
    ASSERT_EQ(series.nu.size(), series.size());
    const fs::path path = m_dir / "cp.h5";
    RunFile::write(path, someParameters(), series, &snap);
    EXPECT_EQ(layoutVersion(path), 2);
    RunFileContents back = RunFile::read(path);
    ASSERT_TRUE(back.checkpoint.has_value());
    EXPECT_TRUE(sameSnapshot(*back.checkpoint, snap));
    EXPECT_TRUE(sameSeries(back.series, series));

    Simulation continued(c, *back.checkpoint);
    const SimulationResult r =
        continued.run([&](const Sample& s, Phase) { back.series.append(s); });
    Simulation whole(c);
    const SimulationResult w = whole.run([&](const Sample& s, Phase) { whole_series.append(s); });
    EXPECT_TRUE(sameBits(r.nu->mean, w.nu->mean));
    EXPECT_TRUE(sameBits(r[kSigma].mean, w[kSigma].mean));
    EXPECT_TRUE(sameSeries(back.series, whole_series));

    const EngineRun& cv = engineRun();
    const fs::path cv_path = m_dir / "cv.h5";
    RunFile::write(cv_path, someParameters(), cv.series, &cv.snapshot);
    EXPECT_EQ(layoutVersion(cv_path), 1);
    EXPECT_FALSE(RunFile::read(cv_path).checkpoint->barostat.has_value());
}
