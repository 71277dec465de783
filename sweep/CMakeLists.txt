add_library(jamsweep_sweep
    Campaign.cpp
    CampaignRun.cpp
    Progress.cpp
    Scheduler.cpp
    TaskIdentity.cpp
    TaskRunner.cpp)
target_include_directories(jamsweep_sweep PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(jamsweep_sweep PUBLIC jamsweep_store jamsweep_engine tomlplusplus::tomlplusplus TBB::tbb Threads::Threads)
