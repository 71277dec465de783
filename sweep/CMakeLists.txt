add_library(jamsweep_sweep
    Campaign.cpp
    CampaignRun.cpp
    FarmMessage.cpp
    Progress.cpp
    Scheduler.cpp
    TaskIdentity.cpp
    TaskOrder.cpp
    TaskRunner.cpp)
target_include_directories(jamsweep_sweep PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(jamsweep_sweep PUBLIC jamsweep_store jamsweep_engine tomlplusplus::tomlplusplus TBB::tbb Threads::Threads)

if(JAMSWEEP_HAVE_MPI)
    target_sources(jamsweep_sweep PRIVATE MpiFarm.cpp MpiSession.cpp)
    target_link_libraries(jamsweep_sweep PUBLIC MPI::MPI_C)
    target_compile_definitions(jamsweep_sweep PUBLIC JAMSWEEP_HAVE_MPI)
    # The C API only: mpi.h would otherwise pull in the deprecated C++ bindings.
    target_compile_definitions(jamsweep_sweep PRIVATE OMPI_SKIP_MPICXX MPICH_SKIP_MPICXX)
endif()
