#include "cli/SlurmCommand.hpp"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <memory>
#include <regex>
#include <string>
#include <vector>

#include "cli/NumberValidators.hpp"
#include "cli/ShellWord.hpp"
#include "engine/Error.hpp"
#include "sweep/Campaign.hpp"
#include "sweep/TaskIdentity.hpp"

namespace jamsweep::cli {

namespace {

struct SlurmOptions {
    std::vector<std::string> files;
    std::string time = "24:00:00", partition, account, output;
    int nodes = 1, threads = 0;
    std::string order; // passed on to run when set
    std::string db;    // passed on to run when set: the campaigns' database
};

// Quoted for bash: single quotes, with any single quote spelled '\'' (always, in the script: its
// text, and so its checksum line, stays that of earlier builds; shellWord for what is printed).
std::string quoted(const std::string& s) {
    std::string out = "'";
    for (char c : s)
        out += c == '\'' ? std::string("'\\''") : std::string(1, c);
    return out + "'";
}

// The value of `#SBATCH --output=`. sbatch reads #SBATCH lines by its own rules, not bash's:
// whitespace ends the value, and quotes, backslashes and '#' are its own syntax, so a directory
// holding one of those is refused (the file is for sbatch, and no quoting of ours is portable
// across its versions); '%' starts one of its file-name patterns (%j), and %% is a literal '%'.
std::string sbatchOutput(const std::filesystem::path& dir, const std::string& name) {
    const std::string d = dir.string();
    if (d.find_first_of(" \t\n\r\v\f\"'\\#") != std::string::npos)
        throwInvalid("campaign directory '" + d +
                     "' holds whitespace, a quote, a backslash or '#', which an #SBATCH line "
                     "cannot carry; move the campaign to a plainer path");
    std::string out;
    for (char c : d)
        out += c == '%' ? std::string("%%") : std::string(1, c);
    return out + "/" + name + "-slurm-%j.out";
}

// A path made absolute, as a project error if the working directory is gone.
std::filesystem::path absolutePath(const std::string& p) {
    std::error_code ec;
    std::filesystem::path out = std::filesystem::absolute(p, ec);
    if (ec) throw Error(ErrorCode::Storage, p + ": " + ec.message());
    return out;
}

// The script's last line: a checksum of the text before it, so that a later `slurm` can tell a
// script it wrote and nobody changed (replaced) from one edited by hand, as docs/cluster.md
// invites for the srun line (kept: refused).
constexpr const char* kChecksumPrefix = "# jamsweep slurm checksum ";

std::string withChecksum(const std::string& text) {
    return text + kChecksumPrefix + fnv1aHex(text) + "\n";
}

bool unchangedSinceWritten(const std::string& text) {
    const std::size_t at = text.rfind(kChecksumPrefix);
    if (at == std::string::npos) return false;
    return withChecksum(text.substr(0, at)) == text;
}

// Written beside the target and renamed over it, so that a failed write leaves an older script
// whole. A `.partial` already there is someone else's: refused, not removed. So is a script there
// that jamsweep did not write or that was edited since.
void writeReplacing(const std::filesystem::path& script, const std::string& text) {
    namespace fs = std::filesystem;
    const fs::path partial = script.string() + ".partial";
    auto fail = [&](const std::string& why) {
        throw Error(ErrorCode::Storage,
                    script.string() + ": cannot write the script (" + why + ")");
    };
    std::error_code ec;
    if (fs::exists(fs::symlink_status(script, ec))) {
        std::ifstream in(script);
        if (!in) fail("it exists and cannot be read to tell whether slurm wrote it");
        const std::string old((std::istreambuf_iterator<char>(in)), {});
        if (old != text && !unchangedSinceWritten(old))
            throwInvalid(script.string() +
                         " exists and is not a script slurm wrote, or was edited since (or was "
                         "written before build 8184db3, without a checksum line); remove it or "
                         "give --output another file");
    }
    if (fs::exists(fs::symlink_status(partial, ec))) fail(partial.string() + " is in the way");
    {
        errno = 0;
        std::ofstream out(partial);
        if (!out)
            fail("cannot create " + partial.string() +
                 (errno ? ": " + std::string(std::strerror(errno)) : std::string()));
        out << text;
        out.close();
        if (out.fail()) {
            fs::remove(partial, ec);
            fail("the write failed");
        }
    }
    fs::permissions(partial, fs::perms::owner_exec, fs::perm_options::add, ec);
    if (!ec) fs::rename(partial, script, ec);
    if (ec) {
        const std::string why = ec.message();
        fs::remove(partial, ec);
        fail(why);
    }
}

// The campaigns' names, "a", "a and b", "a, b and c".
std::string names(const std::vector<Campaign>& cs) {
    std::string out;
    for (std::size_t k = 0; k < cs.size(); ++k)
        out += (k == 0 ? "" : k + 1 == cs.size() ? " and " : ", ") + cs[k].name;
    return out;
}

// The first campaign names the job and its files; the others run in the same job, each with
// its own database, as `run` does on threads.
std::string sbatchScript(const SlurmOptions& o, const std::vector<Campaign>& cs,
                         const std::filesystem::path& binary,
                         const std::vector<std::filesystem::path>& campaigns) {
    const Campaign& c = cs.front();
    const std::filesystem::path dir = campaigns.front().parent_path();
    std::string s = "#!/bin/bash\n";
    s += std::string("# Written by `jamsweep slurm` for campaign") + (cs.size() > 1 ? "s " : " ") +
         names(cs) + ".\n";
    s += "# Submit with sbatch; after a time-limit kill (or any crash) submit it again: the\n";
    s += std::string("# campaign") +
         (cs.size() > 1 ? "s resume from their databases" : " resumes from the database") +
         " and the checkpoints (docs/cluster.md).\n";
    s += "#SBATCH --job-name=jamsweep-" + c.name + "\n";
    s += "#SBATCH --nodes=" + std::to_string(o.nodes) + "\n";
    s += "#SBATCH --exclusive\n";
    s += "#SBATCH --time=" + o.time + "\n";
    if (!o.partition.empty()) s += "#SBATCH --partition=" + o.partition + "\n";
    if (!o.account.empty()) s += "#SBATCH --account=" + o.account + "\n";
    // SIGTERM to every rank two minutes before the limit: running tasks checkpoint, rank 0
    // records them as pending, and the job ends before the SIGKILL.
    s += "#SBATCH --signal=TERM@120\n";
    s += "#SBATCH --output=" + sbatchOutput(dir, c.name) + "\n";
    s += "set -euo pipefail\n";
    s += "cd " + quoted(dir.string()) + "\n";
    s += "# One worker per node with all of its CPUs, plus rank 0, the coordinator and only "
         "writer\n";
    s += "# of the database, as one extra task on the first node (it sleeps between messages).\n";
    s += "# A rank that dies ends the job (--kill-on-bad-exit=1); submitting again resumes.\n";
    s += "# If your site's default MPI plugin is not PMIx, add --mpi=pmix (see srun --mpi=list).\n";
    s += "srun --nodes=\"$SLURM_JOB_NUM_NODES\" --ntasks=\"$((SLURM_JOB_NUM_NODES + 1))\" \\\n";
    s += "     --cpus-per-task=\"$SLURM_CPUS_ON_NODE\" --overcommit --cpu-bind=none "
         "--kill-on-bad-exit=1 \\\n";
    s += "     " + quoted(binary.string()) + " run";
    for (const std::filesystem::path& campaign : campaigns)
        s += " " + quoted(campaign.string());
    s += " --mpi";
    if (!o.db.empty()) s += " --db " + quoted(o.db);
    if (o.threads > 0) s += " --threads " + std::to_string(o.threads);
    if (!o.order.empty()) s += " --order " + o.order;
    s += "\n";
    return s;
}

} // namespace

void addSlurmCommand(CLI::App& app) {
    auto o = std::make_shared<SlurmOptions>();
    CLI::App* cmd = app.add_subcommand(
        "slurm", "Write an sbatch script that runs campaigns with --mpi under srun");
    cmd->add_option("files", o->files,
                    "Campaign files (.toml): one job runs them all, each with its own database")
        ->required();
    cmd->add_option("--nodes", o->nodes, "Nodes (default 1): one worker each")
        ->check(positiveInteger());
    cmd->add_option("--time", o->time, "Time limit, [D-]HH:MM:SS (default 24:00:00)");
    cmd->add_option("--partition", o->partition, "Slurm partition");
    cmd->add_option("--account", o->account, "Slurm account");
    cmd->add_option("--threads", o->threads, "Task slots per worker (default: its node's CPUs)")
        ->check(positiveInteger());
    cmd->add_option("--order", o->order,
                    "Passed to run: longest-first (its default) or shortest-first")
        ->check(CLI::IsMember({"longest-first", "shortest-first"}));
    cmd->add_option("--output", o->output,
                    "Script to write (default: <first campaign's name>.sbatch beside its file)");
    cmd->add_option("--db", o->db,
                    "Passed to run: the campaigns' database (on a file system whose locks do not "
                    "work, one that has; docs/cluster.md)");
    cmd->callback([o, cmd]() {
        std::smatch t;
        if (!std::regex_match(o->time, t,
                              std::regex(R"((?:(\d+)-)?(\d{1,3}):([0-5]\d):([0-5]\d))")))
            throwInvalid("--time: expected [D-]HH:MM:SS, got '" + o->time + "'");
        const long limit_s = (t[1].matched ? std::stol(t[1]) * 86400 : 0) + std::stol(t[2]) * 3600 +
                             std::stol(t[3]) * 60 + std::stol(t[4]);
        // 0 is Slurm's "the partition's limit"; a limit within the 2 minutes the script keeps for
        // checkpointing (--signal=TERM@120) would stop the job before a task could start.
        if (limit_s > 0 && limit_s <= 120)
            throwInvalid("--time " + o->time +
                         ": within the 2 minutes before the limit that the "
                         "script keeps for checkpointing; give a longer one (or 00:00:00 for the "
                         "partition's limit)");
        // Slurm takes a comma-separated list of partitions; names are letters, digits, _ . -
        const std::regex partitions(R"([A-Za-z0-9_.-]+(,[A-Za-z0-9_.-]+)*)");
        const std::regex name(R"([A-Za-z0-9_.-]+)");
        if (cmd->count("--partition") > 0 && !std::regex_match(o->partition, partitions))
            throwInvalid("--partition '" + o->partition +
                         "': not a partition name or a comma-separated list of them (letters, "
                         "digits, _ . -)");
        if (cmd->count("--account") > 0 && !std::regex_match(o->account, name))
            throwInvalid("--account '" + o->account +
                         "': not an account name (letters, digits, "
                         "_ . -)");
        if (!o->db.empty()) o->db = absolutePath(o->db).string();
        std::vector<Campaign> cs;
        std::vector<std::filesystem::path> campaigns;
        for (const std::string& f : o->files) {
            cs.push_back(loadCampaign(f)); // refuse a bad file now, not in the queue
            campaigns.push_back(absolutePath(f));
        }
        // Two texts of one campaign name beside each other share a database, which run refuses:
        // say so now, not after the job has waited in the queue.
        for (std::size_t i = 0; i < cs.size(); ++i)
            for (std::size_t j = i + 1; j < cs.size(); ++j)
                if (cs[i].name == cs[j].name &&
                    campaigns[i].parent_path() == campaigns[j].parent_path() &&
                    cs[i].text != cs[j].text)
                    throwInvalid(o->files[i] + " and " + o->files[j] +
                                 " are two texts of campaign " + cs[i].name +
                                 ", whose database they would share");
        std::error_code ec;
        const std::filesystem::path binary = std::filesystem::read_symlink("/proc/self/exe", ec);
        if (ec) throw Error(ErrorCode::Storage, "cannot find this program's path: " + ec.message());
        const std::filesystem::path script =
            o->output.empty() ? campaigns.front().parent_path() / (cs.front().name + ".sbatch")
                              : absolutePath(o->output);
        if (std::filesystem::is_directory(script, ec))
            throwInvalid("--output " + script.string() +
                         ": a directory; give the script's file name");
        std::string targets;
        for (const std::filesystem::path& campaign : campaigns)
            targets += (targets.empty() ? "" : " ") + shellWord(campaign.string());
        // sbatchScript may refuse
        writeReplacing(script, withChecksum(sbatchScript(*o, cs, binary, campaigns)));
        // While the job runs, the database is read on its first node (over NFS a reader on
        // another host cannot share SQLite's WAL index: docs/cluster.md).
        const std::string status = shellWord(binary.string()) + " status " + targets +
                                   (o->db.empty() ? "" : " --db " + shellWord(o->db));
        std::printf("wrote %s (%d node%s, time limit %s)\n"
                    "submit it:      sbatch %s\n"
                    "watch it:       srun --jobid=JOBID --overlap -N1 -n1 -w FIRSTNODE %s\n"
                    "between jobs:   %s\n"
                    "after a time-limit kill or a crash, submit the same script again: the "
                    "campaign%s\n",
                    script.c_str(), o->nodes, o->nodes == 1 ? "" : "s", o->time.c_str(),
                    shellWord(script.string()).c_str(), status.c_str(), status.c_str(),
                    cs.size() > 1 ? "s resume" : " resumes");
    });
}

} // namespace jamsweep::cli
