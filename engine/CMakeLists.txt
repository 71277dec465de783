add_library(jamsweep_engine
    NeighbourList.cpp
    Packing.cpp
    Simulation.cpp
    SimulationConfig.cpp)
target_include_directories(jamsweep_engine PUBLIC ${PROJECT_SOURCE_DIR})
target_compile_features(jamsweep_engine PUBLIC cxx_std_20)
