# Writes the code version (git describe) into a header at build time, so that every task records
# the commit it ran with. Only rewrites the header when the version changes.
execute_process(COMMAND git describe --always --dirty --tags
    WORKING_DIRECTORY ${SOURCE_DIR} OUTPUT_VARIABLE version OUTPUT_STRIP_TRAILING_WHITESPACE
    ERROR_QUIET RESULT_VARIABLE rc)
if(NOT rc EQUAL 0 OR version STREQUAL "")
    set(version "unknown")
endif()
set(content "#pragma once\n#define JAMSWEEP_VERSION \"${version}\"\n")
if(EXISTS ${OUTPUT})
    file(READ ${OUTPUT} old)
endif()
if(NOT "${old}" STREQUAL "${content}")
    file(WRITE ${OUTPUT} "${content}")
endif()
