#pragma once
// The HDF5 file of one task: its parameters, the time series of its samples and, while the task is
// unfinished, the checkpoint it resumes from (a finished task's file keeps its final state). The
// layout (H5MD-style) is in docs/runfile.md.
#include <array>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <variant>
#include <vector>

#include "engine/ContactSums.hpp"
#include "engine/Observable.hpp"
#include "engine/SimulationSnapshot.hpp"

namespace jamsweep {

using AttributeValue = std::variant<std::int64_t, double, std::string>;

// Written as attributes of /parameters, in this order.
struct RunParameters {
    std::vector<std::pair<std::string, AttributeValue>> values;

    // Replaces the value of an existing key, or appends the key.
    void set(std::string key, AttributeValue value);
    const AttributeValue* find(std::string_view key) const;

    bool operator==(const RunParameters&) const = default;
};

// The samples of a run as columns; all columns have size() entries.
struct TimeSeries {
    std::vector<std::uint64_t> step;
    std::vector<double> strain;
    std::array<std::vector<double>, kObservableCount> values;
    std::vector<double> nu; // constant pressure only: the volume fraction; else empty

    void append(const Sample& s);
    Sample sample(std::size_t i) const;
    std::size_t size() const noexcept { return step.size(); }
    // Keeps the first n samples (all of them if there are fewer): a resumed run drops the samples
    // taken after its checkpoint, since it takes them again.
    void truncate(std::size_t n);
};

// How far a run file's task has got, read without its series or arrays (for status).
struct RunFileProgress {
    std::string task_key;                         // empty if the file has none
    std::optional<std::uint64_t> checkpoint_step; // none in a file without a checkpoint
};

struct RunFileContents {
    RunParameters parameters;
    TimeSeries series;
    std::optional<SimulationSnapshot> checkpoint;
};

class RunFile {
public:
    // Writes the whole file atomically: to "<path>.tmp.<pid>", then fsync and rename(2) over
    // path, so that a kill -9 at any moment leaves either the old or the new complete file.
    // Creates parent directories. Throws Error(InvalidInput) for an empty, repeated or too long
    // parameter key and for a string value that is too long or has a NUL character,
    // Error(Storage) for file trouble; on failure the old file is untouched and the temporary
    // file is removed. One writer per path per process.
    static void write(const std::filesystem::path& path, const RunParameters& params,
                      const TimeSeries& series, const SimulationSnapshot* checkpoint);
    // Throws Error(Storage, "<path>: <reason>") for a missing, corrupt or foreign file. Never
    // modifies the file.
    static RunFileContents read(const std::filesystem::path& path);
    // The task key and checkpoint step only; throws as read() does.
    static RunFileProgress readProgress(const std::filesystem::path& path);

    // Layout version in the root attribute "jamsweep_run_file"; read() refuses other versions.
    // Version 2 adds the constant-pressure data (/observables/nu, the barostat's state in the
    // checkpoint); constant-volume runs are still written, and read, as version 1.
    static constexpr std::int64_t kLayoutVersion = 2;
    static constexpr std::int64_t kConstantVolumeLayout = 1;
    // Longest parameter key or string value: longer ones would leave the checksummed object
    // header (docs/runfile.md).
    static constexpr std::size_t kMaxParameterBytes = 16384;
};

} // namespace jamsweep
