include(GoogleTest)
# Every test binary links this: it removes the binary's directories under /tmp once its tests pass.
add_library(jamsweep_test_cleanup OBJECT TempDirCleanup.cpp)
target_link_libraries(jamsweep_test_cleanup PRIVATE GTest::gtest)
add_executable(engine_tests
    engine/BlockingAccumulatorTest.cpp
    engine/BlockingCovarianceTest.cpp
    engine/ConservationTest.cpp
    engine/ConstantPressureTest.cpp
    engine/ContactForcesTest.cpp
    engine/ContactLawTest.cpp
    engine/DeterminismTest.cpp
    engine/EnergyBalanceTest.cpp
    engine/LeesEdwardsBoxTest.cpp
    engine/NeighbourListTest.cpp
    engine/PackingTest.cpp
    engine/SimulationConfigTest.cpp)
target_link_libraries(engine_tests PRIVATE jamsweep_engine GTest::gtest_main)
gtest_discover_tests(engine_tests DISCOVERY_TIMEOUT 60)

add_executable(cli_tests cli/SimulateCommandTest.cpp cli/CampaignCommandsTest.cpp
    cli/SlurmCommandTest.cpp cli/SignalSafeUtcTest.cpp)
target_link_libraries(cli_tests PRIVATE jamsweep_sweep GTest::gtest_main)
target_compile_definitions(cli_tests PRIVATE JAMSWEEP_BINARY="$<TARGET_FILE:jamsweep>")
if(JAMSWEEP_HAVE_MPI)
    target_compile_definitions(cli_tests PRIVATE JAMSWEEP_TEST_HAVE_MPI)
endif()
add_dependencies(cli_tests jamsweep)
gtest_discover_tests(cli_tests DISCOVERY_TIMEOUT 60)
# All of them once more against the front end built without the MPI backend (one CTest entry,
# which runs them in one process; tests/cli/RunBinary.hpp reads the variables).
if(JAMSWEEP_HAVE_MPI)
    add_dependencies(cli_tests jamsweep_nompi)
    add_test(NAME nompi.CliTests COMMAND cli_tests)
    set_tests_properties(nompi.CliTests PROPERTIES ENVIRONMENT
        "JAMSWEEP_TEST_BINARY=$<TARGET_FILE:jamsweep_nompi>;JAMSWEEP_TEST_WITHOUT_MPI=1")
endif()

add_executable(sweep_campaign_tests sweep/CampaignTest.cpp sweep/FarmMessageTest.cpp
    sweep/ProgressTest.cpp sweep/SchedulerTest.cpp sweep/TaskOrderTest.cpp)
target_link_libraries(sweep_campaign_tests PRIVATE jamsweep_sweep GTest::gtest_main)
target_compile_definitions(sweep_campaign_tests PRIVATE
    JAMSWEEP_CAMPAIGNS_DIR="${PROJECT_SOURCE_DIR}/campaigns")
gtest_discover_tests(sweep_campaign_tests DISCOVERY_TIMEOUT 60)

add_executable(store_runfile_tests store/RunFileTest.cpp)
target_link_libraries(store_runfile_tests PRIVATE jamsweep_store GTest::gtest_main)
gtest_discover_tests(store_runfile_tests DISCOVERY_TIMEOUT 60)

add_executable(store_tests store/ResultStoreTest.cpp store/ProcessRecordTest.cpp
    store/TaskQueriesTest.cpp
    store/DatabaseHeaderTest.cpp
    store/RunsDirectoryTest.cpp)
target_link_libraries(store_tests PRIVATE jamsweep_store GTest::gtest_main SQLite::SQLite3)
target_compile_definitions(store_tests PRIVATE
    JAMSWEEP_TEST_DATA_DIR="${PROJECT_SOURCE_DIR}/tests/store/data")
gtest_discover_tests(store_tests DISCOVERY_TIMEOUT 60)

add_executable(sweep_tests sweep/TaskIdentityTest.cpp sweep/TaskRunnerTest.cpp sweep/ResumeTest.cpp
    sweep/CorrelationRerunTest.cpp)
target_link_libraries(sweep_tests PRIVATE jamsweep_sweep GTest::gtest_main)
target_compile_definitions(sweep_tests PRIVATE JAMSWEEP_BINARY="$<TARGET_FILE:jamsweep>")
add_dependencies(sweep_tests jamsweep)
gtest_discover_tests(sweep_tests DISCOVERY_TIMEOUT 60 PROPERTIES RUN_SERIAL TRUE)

# The MPI backend under Open MPI's mpirun on this machine (a coordinator and two workers).
if(JAMSWEEP_HAVE_MPI)
    # Rank 0 and a worker with a stop at the worst moment (a program, as the farm needs MPI).
    add_executable(farm_stop_probe sweep/FarmStopProbe.cpp)
    target_link_libraries(farm_stop_probe PRIVATE jamsweep_sweep_mpi)
    add_executable(sweep_mpi_tests sweep/MpiFarmTest.cpp)
    target_link_libraries(sweep_mpi_tests PRIVATE jamsweep_sweep GTest::gtest_main)
    target_compile_definitions(sweep_mpi_tests PRIVATE JAMSWEEP_BINARY="$<TARGET_FILE:jamsweep>"
        JAMSWEEP_MPIEXEC="${MPIEXEC_EXECUTABLE}"
        JAMSWEEP_STOP_PROBE="$<TARGET_FILE:farm_stop_probe>")
    add_dependencies(sweep_mpi_tests jamsweep farm_stop_probe)
    gtest_discover_tests(sweep_mpi_tests DISCOVERY_TIMEOUT 60 PROPERTIES RUN_SERIAL TRUE)
endif()

# The independent code: jamsweep against LAMMPS (Debian's lammps) at two state points of each
# contact law, at N = 500 with three seeds (N = 1728 and two seeds took 245 s for the linear law
# alone; the README gives both). Skipped (exit 77) where lmp is not installed; scripts/test.sh
# installs it.
find_package(Python3 COMPONENTS Interpreter)
if(Python3_FOUND)
    # The README's table of the paper against jamsweep is docs/results/report.md's, copied.
    add_test(NAME docs.ReadmeTableIsTheReports
        COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/scripts/readme-table.py --check)
    # The build's version: "-dirty" for changed sources, not for the campaign's snapshots.
    add_test(NAME build.VersionIsDirtyOnlyForSources
        COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/tests/cmake/version_test.py
                --cmake ${CMAKE_COMMAND} --script ${PROJECT_SOURCE_DIR}/cmake/Version.cmake)
    # The arithmetic of the result-check scripts in bench/ against closed forms.
    add_test(NAME bench.EnsembleShift
        COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/tests/bench/ensemble_shift_test.py)
    # The same script on the run files of tiny campaigns that jamsweep runs (about 4 s); it reads
    # them with h5dump (hdf5-tools, which scripts/install-deps.sh installs).
    find_program(JAMSWEEP_H5DUMP h5dump)
    if(JAMSWEEP_H5DUMP)
        add_test(NAME bench.EnsembleShiftRunFiles
            COMMAND ${Python3_EXECUTABLE}
                    ${PROJECT_SOURCE_DIR}/tests/bench/ensemble_shift_runs_test.py
                    --jamsweep $<TARGET_FILE:jamsweep>)
    else()
        message(WARNING "h5dump not found: bench.EnsembleShiftRunFiles is not built")
    endif()
    add_test(NAME bench.FiniteSize
        COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/tests/bench/finite_size_test.py)
    add_test(NAME bench.InversionLeaveOneOut
        COMMAND ${Python3_EXECUTABLE}
                ${PROJECT_SOURCE_DIR}/tests/bench/inversion_leave_one_out_test.py)
    add_test(NAME engine.LammpsAgreement
        COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/bench/lammps/compare.py
                --jamsweep $<TARGET_FILE:jamsweep> --n 500 --seeds 1,2,3)
    add_test(NAME engine.LammpsAgreementHertz
        COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/bench/lammps/compare.py
                --jamsweep $<TARGET_FILE:jamsweep> --law hertz --n 500 --seeds 1,2,3
                --prod-strain 10)
    set_tests_properties(engine.LammpsAgreement engine.LammpsAgreementHertz PROPERTIES
        SKIP_RETURN_CODE 77 TIMEOUT 1200 RUN_SERIAL TRUE)
endif()

add_executable(analysis_tests
    analysis/CriticalPointTest.cpp
    analysis/CsvFileTest.cpp
    analysis/DirectComparisonTest.cpp
    analysis/EnergyBalanceTest.cpp
    analysis/GnuplotTest.cpp
    analysis/InversionTest.cpp
    analysis/ModelAnalysisTest.cpp
    analysis/MonotoneInterpolantTest.cpp
    analysis/StatePointTest.cpp
    analysis/TopUpPlanTest.cpp
    analysis/WeightedFitTest.cpp)
target_link_libraries(analysis_tests PRIVATE jamsweep_analysis GTest::gtest_main)
gtest_discover_tests(analysis_tests DISCOVERY_TIMEOUT 60)

add_executable(cli_analysis_tests cli/AnalysisCommandsTest.cpp)
target_link_libraries(cli_analysis_tests PRIVATE jamsweep_analysis GTest::gtest_main)
target_compile_definitions(cli_analysis_tests PRIVATE JAMSWEEP_BINARY="$<TARGET_FILE:jamsweep>")
target_include_directories(cli_analysis_tests PRIVATE ${PROJECT_SOURCE_DIR}/tests/cli)
add_dependencies(cli_analysis_tests jamsweep)
gtest_discover_tests(cli_analysis_tests DISCOVERY_TIMEOUT 60)

# The tests outside engine/ drive the libraries (built -O3) and the binary, so their own code
# needs no optimization: -O1 compiles it in about 60% of the time (gtest's and the helpers'
# templates). engine_tests keeps -O3: it instantiates the pair loop and the laws itself.
foreach(t cli_tests sweep_campaign_tests store_runfile_tests store_tests sweep_tests
          analysis_tests cli_analysis_tests)
    target_compile_options(${t} PRIVATE $<$<CONFIG:Release>:-O1>)
endforeach()
target_compile_options(jamsweep_test_cleanup PRIVATE $<$<CONFIG:Release>:-O1>)
if(JAMSWEEP_HAVE_MPI)
    target_compile_options(sweep_mpi_tests PRIVATE $<$<CONFIG:Release>:-O1>)
    target_compile_options(farm_stop_probe PRIVATE $<$<CONFIG:Release>:-O1>)
endif()
foreach(t engine_tests cli_tests sweep_campaign_tests store_runfile_tests store_tests sweep_tests
          analysis_tests cli_analysis_tests)
    target_link_libraries(${t} PRIVATE jamsweep_test_cleanup)
endforeach()
if(JAMSWEEP_HAVE_MPI)
    target_link_libraries(sweep_mpi_tests PRIVATE jamsweep_test_cleanup)
endif()
