#include "sweep/CampaignRun.hpp"

#include "sweep/CheckpointHeld.hpp"
#include "sweep/TaskIdentity.hpp"

namespace jamsweep {

std::filesystem::path defaultDatabasePath(const Campaign& c) {
    const std::filesystem::path dir =
        c.path.empty() ? std::filesystem::path(".") : c.path.parent_path();
    return (dir.empty() ? std::filesystem::path(".") : dir) / (c.name + ".sqlite");
}

std::vector<TaskSpec> campaignTaskSpecs(const Campaign& campaign) {
    std::vector<TaskSpec> specs;
    for (SimulationConfig config : expandTasks(campaign)) {
        config.nu = canonicalGridValue(config.nu);
        config.shear_rate = canonicalGridValue(config.shear_rate);
        if (config.ensemble == Ensemble::ConstantPressure)
            config.pi_target = canonicalGridValue(config.pi_target);
        config.dt = effectiveTimeStep(config);
        TaskSpec spec;
        const TaskIdentity id = taskIdentity(config);
        spec.key = id.key;
        spec.hash = id.hash;
        spec.config = config;
        spec.cost = taskCost(config);
        spec.run_file = id.hash + ".h5";
        specs.push_back(std::move(spec));
    }
    return specs;
}

PreparedCampaign prepareCampaign(ResultStore& store, const Campaign& campaign) {
    // Expand (and so validate) everything before the first write.
    const std::vector<TaskSpec> specs = campaignTaskSpecs(campaign);
    PreparedCampaign p;
    p.interrupted_reset = static_cast<std::size_t>(store.resetInterrupted());
    p.campaign_id = store.upsertCampaign(campaign.name, campaign.path.string(), campaign.text,
                                         fnv1aHex(campaign.text));
    std::vector<std::string> keys;
    for (const TaskSpec& spec : specs) {
        store.addTask(p.campaign_id, spec);
        keys.push_back(spec.key);
    }
    p.unlinked = static_cast<std::size_t>(store.unlinkTasksNotIn(p.campaign_id, keys));
    p.retried = static_cast<std::size_t>(store.retryFailed(p.campaign_id, campaign.max_attempts));
    for (TaskRow& row : store.campaignTasks(p.campaign_id)) {
        ++p.total;
        if (row.status == TaskStatus::Done)
            ++p.done;
        else if (row.status == TaskStatus::Failed) {
            ++p.failed;
            p.failed_ids.push_back(row.id);
        } else {
            if (checkpointHeld(store.runsDirectory(), row) > 0.0) ++p.checkpointed;
            p.open.push_back(std::move(row));
        }
    }
    return p;
}

} // namespace jamsweep
