# Every command but run/resume is compiled once; RunCommand.cpp, the only file that differs
# without the MPI backend (JAMSWEEP_HAVE_MPI, from jamsweep_sweep_mpi), once per binary.
add_library(jamsweep_cli OBJECT main.cpp FillCorrelationsCommand.cpp FitCommand.cpp
    InvertCommand.cpp MachineDescription.cpp QueryCommand.cpp
    ReportCommand.cpp SimulateCommand.cpp SlurmCommand.cpp StatusCommand.cpp StopSignal.cpp
    TopUpCommand.cpp)
target_link_libraries(jamsweep_cli PUBLIC jamsweep_sweep jamsweep_analysis jamsweep_engine
    CLI11::CLI11)
target_include_directories(jamsweep_cli PUBLIC ${PROJECT_BINARY_DIR}/generated)
add_dependencies(jamsweep_cli jamsweep_version)

add_executable(jamsweep RunCommand.cpp)
target_link_libraries(jamsweep PRIVATE jamsweep_cli)
if(JAMSWEEP_HAVE_MPI)
    target_link_libraries(jamsweep PRIVATE jamsweep_sweep_mpi)
    # The same front end without the MPI backend, as -DJAMSWEEP_MPI=OFF builds it: CTest runs the
    # command-line tests against it too (tests/CMakeLists.txt), without a second build.
    add_executable(jamsweep_nompi RunCommand.cpp)
    target_link_libraries(jamsweep_nompi PRIVATE jamsweep_cli)
    # Named jamsweep like the real one (processes record the command as typed): cli/nompi/jamsweep.
    set_target_properties(jamsweep_nompi PROPERTIES OUTPUT_NAME jamsweep
        RUNTIME_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/nompi)
endif()

# The front end parses arguments and calls the libraries, which keep -O3: at -O1 CLI11's
# header-only templates compile in 99 s instead of 169 s (all of cli/, 2 cores).
foreach(t jamsweep_cli jamsweep jamsweep_nompi)
    if(TARGET ${t})
        target_compile_options(${t} PRIVATE $<$<CONFIG:Release>:-O1>)
    endif()
endforeach()
