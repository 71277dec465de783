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

add_executable(cli_tests cli/SimulateCommandTest.cpp)
target_link_libraries(cli_tests PRIVATE GTest::gtest_main)
target_compile_definitions(cli_tests PRIVATE JAMSWEEP_BINARY="$<TARGET_FILE:jamsweep>")
add_dependencies(cli_tests jamsweep)
gtest_discover_tests(cli_tests DISCOVERY_TIMEOUT 60)
