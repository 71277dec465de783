#include "cli/SlurmCommand.hpp"

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <regex>
#include <string>

#include "engine/Error.hpp"
#include "sweep/Campaign.hpp"

namespace jamsweep::cli {

namespace {

struct SlurmOptions {
    std::string file, time = "24:00:00", partition, account, output;
    int nodes = 1, threads = 0;
    std::string order; // passed on to run when set
};

// Quoted for bash: single quotes, with any single quote spelled '\''.
std::string quoted(const std::string& s) {
    std::string out = "'";
    for (char c : s)
        out += c == '\'' ? std::string("'\\''") : std::string(1, c);
    return out + "'";
}

std::string sbatchScript(const SlurmOptions& o, const Campaign& c,
                         const std::filesystem::path& binary,
                         const std::filesystem::path& campaign) {
    const std::filesystem::path dir = campaign.parent_path();
    std::string s = "#!/bin/bash\n";
    s += "# Written by `jamsweep slurm` for campaign " + c.name + ".\n";
    s += "# Submit with sbatch; after a time-limit kill (or any crash) submit it again: the\n";
    s += "# campaign resumes from the database and the checkpoints (docs/cluster.md).\n";
    s += "#SBATCH --job-name=jamsweep-" + c.name + "\n";
    s += "#SBATCH --nodes=" + std::to_string(o.nodes) + "\n";
    s += "#SBATCH --exclusive\n";
    s += "#SBATCH --time=" + o.time + "\n";
    if (!o.partition.empty()) s += "#SBATCH --partition=" + o.partition + "\n";
    if (!o.account.empty()) s += "#SBATCH --account=" + o.account + "\n";
    // SIGTERM to every rank two minutes before the limit: running tasks checkpoint, rank 0
    // records them as pending, and the job ends before the SIGKILL.
    s += "#SBATCH --signal=TERM@120\n";
    s += "#SBATCH --output=" + (dir / (c.name + "-slurm-%j.out")).string() + "\n";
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
    s += "     " + quoted(binary.string()) + " run " + quoted(campaign.string()) + " --mpi";
    if (o.threads > 0) s += " --threads " + std::to_string(o.threads);
    if (!o.order.empty()) s += " --order " + o.order;
    s += "\n";
    return s;
}

} // namespace

void addSlurmCommand(CLI::App& app) {
    auto o = std::make_shared<SlurmOptions>();
    CLI::App* cmd = app.add_subcommand(
        "slurm", "Write an sbatch script that runs a campaign with --mpi under srun");
    cmd->add_option("file", o->file, "Campaign file (.toml)")->required();
    cmd->add_option("--nodes", o->nodes, "Nodes (default 1): one worker each")
        ->check(CLI::PositiveNumber);
    cmd->add_option("--time", o->time, "Time limit, [D-]HH:MM:SS (default 24:00:00)");
    cmd->add_option("--partition", o->partition, "Slurm partition");
    cmd->add_option("--account", o->account, "Slurm account");
    cmd->add_option("--threads", o->threads, "Task slots per worker (default: its node's CPUs)")
        ->check(CLI::PositiveNumber);
    cmd->add_option("--order", o->order,
                    "Passed to run: longest-first (its default) or shortest-first")
        ->check(CLI::IsMember({"longest-first", "shortest-first"}));
    cmd->add_option("--output", o->output,
                    "Script to write (default: <campaign name>.sbatch beside the file)");
    cmd->callback([o]() {
        if (!std::regex_match(o->time, std::regex(R"((\d+-)?\d{1,3}:[0-5]\d:[0-5]\d)")))
            throwInvalid("--time: expected [D-]HH:MM:SS, got '" + o->time + "'");
        const std::regex plain(R"([A-Za-z0-9_.-]*)");
        if (!std::regex_match(o->partition, plain)) throwInvalid("--partition: not a name");
        if (!std::regex_match(o->account, plain)) throwInvalid("--account: not a name");
        const Campaign c = loadCampaign(o->file); // refuse a bad file now, not in the queue
        const std::filesystem::path campaign = std::filesystem::absolute(o->file);
        const std::filesystem::path binary = std::filesystem::read_symlink("/proc/self/exe");
        const std::filesystem::path script = o->output.empty()
                                                 ? campaign.parent_path() / (c.name + ".sbatch")
                                                 : std::filesystem::absolute(o->output);
        {
            std::ofstream out(script);
            out << sbatchScript(*o, c, binary, campaign);
            if (!out.flush())
                throw Error(ErrorCode::Storage, script.string() + ": cannot write the script");
        }
        std::filesystem::permissions(script, std::filesystem::perms::owner_exec,
                                     std::filesystem::perm_options::add);
        std::printf("wrote %s (%d nodes, time limit %s)\n"
                    "submit it:      sbatch %s\n"
                    "watch it:       jamsweep status %s   (see docs/cluster.md while it runs)\n"
                    "after a time-limit kill or a crash, submit the same script again: the "
                    "campaign resumes\n",
                    script.c_str(), o->nodes, o->time.c_str(), script.c_str(), campaign.c_str());
    });
}

} // namespace jamsweep::cli
