# The analysis layer: fits, nu_c, the inversion and the reports. It reads the store only.
add_library(jamsweep_analysis
    CriticalPoint.cpp
    CsvFile.cpp
    DirectComparison.cpp
    EnergyBalance.cpp
    Gnuplot.cpp
    Inversion.cpp
    ModelAnalysis.cpp
    MonotoneInterpolant.cpp
    Report.cpp
    StatePoint.cpp
    TopUpPlan.cpp
    WeightedFit.cpp)
target_include_directories(jamsweep_analysis PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(jamsweep_analysis PUBLIC jamsweep_store Eigen3::Eigen)
