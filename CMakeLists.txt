cmake_minimum_required(VERSION 3.25)
project(jamsweep VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
    set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
# -O3 for the libraries of every Release build (the front end and most tests build at -O1 in
# Release: cli/ and tests/CMakeLists.txt).
set(JAMSWEEP_OPTIMIZATION "-O3" CACHE STRING "Optimization flag of Release builds")
set(CMAKE_CXX_FLAGS_RELEASE "${JAMSWEEP_OPTIMIZATION} -DNDEBUG")
add_compile_options(-Wall -Wextra)
# GCC 12 reports false -Wrestrict positives inside libstdc++'s std::string at -O3 (GCC bugs 105329
# and 105651, fixed in 13): string code that is correct trips it.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
    add_compile_options(-Wno-restrict)
endif()
option(JAMSWEEP_WERROR "Treat warnings as errors" OFF)
if(JAMSWEEP_WERROR)
    add_compile_options(-Werror)
endif()
# Results are bitwise reproducible for a given build; contraction into FMA would make them depend
# on the instruction set, so it is off.
add_compile_options(-ffp-contract=off)

# All dependencies are Debian 12 packages (scripts/install-deps.sh); nothing is fetched.
find_package(TBB REQUIRED)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(SQLite3 REQUIRED)
find_package(HDF5 REQUIRED COMPONENTS C)
find_package(GTest REQUIRED)
find_package(tomlplusplus REQUIRED)
find_package(CLI11 REQUIRED)
find_package(Threads REQUIRED)

# The MPI backend (docs/cluster.md): on when MPI (Debian: libopenmpi-dev) is found; without it, or
# with -DJAMSWEEP_MPI=OFF, everything else builds and `run --mpi` says the build lacks it.
option(JAMSWEEP_MPI "Build the MPI backend when MPI is found" ON)
set(JAMSWEEP_HAVE_MPI OFF)
if(JAMSWEEP_MPI)
    find_package(MPI COMPONENTS C)
    if(MPI_C_FOUND)
        set(JAMSWEEP_HAVE_MPI ON)
    else()
        message(STATUS "MPI not found: building without the MPI backend")
    endif()
endif()
message(STATUS "jamsweep MPI backend: ${JAMSWEEP_HAVE_MPI}")

add_custom_target(jamsweep_version
    COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
            -DOUTPUT=${PROJECT_BINARY_DIR}/generated/jamsweep_version.hpp
            -P ${PROJECT_SOURCE_DIR}/cmake/Version.cmake
    BYPRODUCTS ${PROJECT_BINARY_DIR}/generated/jamsweep_version.hpp)

add_subdirectory(engine)
add_subdirectory(store)
add_subdirectory(sweep)
add_subdirectory(analysis)
add_subdirectory(cli)
add_subdirectory(bench)

enable_testing()
add_subdirectory(tests)
