include(GoogleTest)
add_executable(engine_tests
    engine/BlockingAccumulatorTest.cpp
    engine/ConservationTest.cpp
    engine/ContactLawTest.cpp
    engine/DeterminismTest.cpp
    engine/EnergyBalanceTest.cpp
    engine/LeesEdwardsBoxTest.cpp
    engine/NeighbourListTest.cpp
    engine/SimulationConfigTest.cpp)
target_link_libraries(engine_tests PRIVATE jamsweep_engine GTest::gtest_main)
gtest_discover_tests(engine_tests DISCOVERY_TIMEOUT 60)
