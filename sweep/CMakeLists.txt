add_library(jamsweep_sweep
    Campaign.cpp
    CampaignRun.cpp
    CheckpointHeld.cpp
    CorrelationFill.cpp
    CorrelationRerun.cpp
    FarmMessage.cpp
    Progress.cpp
    Scheduler.cpp
    SweepReport.cpp
    TaskIdentity.cpp
    TaskOrder.cpp
    TaskRunner.cpp)
target_include_directories(jamsweep_sweep PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(jamsweep_sweep PUBLIC jamsweep_store jamsweep_engine tomlplusplus::tomlplusplus TBB::tbb Threads::Threads)

# The MPI backend is a library of its own on top: a front end built without it (the command-line
# tests' cli/nompi/jamsweep, or -DJAMSWEEP_MPI=OFF) links jamsweep_sweep alone.
if(JAMSWEEP_HAVE_MPI)
    add_library(jamsweep_sweep_mpi MpiFarm.cpp MpiSession.cpp)
    target_link_libraries(jamsweep_sweep_mpi PUBLIC jamsweep_sweep MPI::MPI_C)
    target_compile_definitions(jamsweep_sweep_mpi PUBLIC JAMSWEEP_HAVE_MPI)
    # The C API only: mpi.h would otherwise pull in the deprecated C++ bindings.
    target_compile_definitions(jamsweep_sweep_mpi PRIVATE OMPI_SKIP_MPICXX MPICH_SKIP_MPICXX)
endif()
