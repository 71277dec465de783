# Writes the code version (git describe) into a header at build time, so that every task records
# the commit it ran with. Only rewrites the header when the version changes.
#
# "-dirty" means the build's sources differ from the commit. Changes under docs/ and campaigns/
# and to Markdown are not sources: reproduce-paper.sh's snapshots rewrite docs/results/ while the
# campaign runs, and git describe --dirty called every build of that time dirty.
execute_process(COMMAND git describe --always --tags
    WORKING_DIRECTORY ${SOURCE_DIR} OUTPUT_VARIABLE version OUTPUT_STRIP_TRAILING_WHITESPACE
    ERROR_QUIET RESULT_VARIABLE rc)
if(NOT rc EQUAL 0 OR version STREQUAL "")
    set(version "unknown")
else()
    execute_process(COMMAND git status --porcelain --untracked-files=no -- .
                            ":(exclude)docs" ":(exclude)campaigns" ":(exclude)*.md"
        WORKING_DIRECTORY ${SOURCE_DIR} OUTPUT_VARIABLE changed
        OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET RESULT_VARIABLE status_rc)
    if(NOT status_rc EQUAL 0 OR NOT changed STREQUAL "")
        set(version "${version}-dirty")
    endif()
endif()
set(content "#pragma once\n#define JAMSWEEP_VERSION \"${version}\"\n")
if(EXISTS ${OUTPUT})
    file(READ ${OUTPUT} old)
endif()
if(NOT "${old}" STREQUAL "${content}")
    file(WRITE ${OUTPUT} "${content}")
endif()
