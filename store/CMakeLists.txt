add_library(jamsweep_store
    Database.cpp
    DatabaseHeader.cpp
    Statement.cpp
    Transaction.cpp
    ProcessLock.cpp
    ProcessLog.cpp
    ProcessRecord.cpp
    ResultReader.cpp
    ResultStore.cpp
    RunFile.cpp
    RunsDirectory.cpp
    TaskListing.cpp
    ResultQuery.cpp
    TaskQueries.cpp)
target_include_directories(jamsweep_store PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(jamsweep_store PUBLIC jamsweep_engine SQLite::SQLite3 hdf5::hdf5)
# The run files' /h5md/creator@version comes from the generated jamsweep_version.hpp.
target_include_directories(jamsweep_store PRIVATE ${PROJECT_BINARY_DIR}/generated)
add_dependencies(jamsweep_store jamsweep_version)
