add_executable(jamsweep main.cpp SimulateCommand.cpp)
target_link_libraries(jamsweep PRIVATE jamsweep_engine CLI11::CLI11)
target_compile_definitions(jamsweep PRIVATE JAMSWEEP_VERSION="${JAMSWEEP_GIT_DESCRIBE}")
