add_executable(jamsweep main.cpp FitCommand.cpp InvertCommand.cpp QueryCommand.cpp
    ReportCommand.cpp RunCommand.cpp SimulateCommand.cpp SlurmCommand.cpp StatusCommand.cpp
    StopSignal.cpp TopUpCommand.cpp)
target_link_libraries(jamsweep PRIVATE jamsweep_sweep jamsweep_analysis jamsweep_engine CLI11::CLI11)
target_include_directories(jamsweep PRIVATE ${PROJECT_BINARY_DIR}/generated)
add_dependencies(jamsweep jamsweep_version)
