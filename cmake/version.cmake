# Run at every build (cmake -DSOURCE_DIR=... -DOUT=... -P version.cmake): writes OUT,
# the formica version as `git describe --always --dirty --tags` of the commit built,
# and rewrites it only when that changed, so only this one file recompiles.
execute_process(COMMAND git describe --always --dirty --tags
                WORKING_DIRECTORY ${SOURCE_DIR}
                OUTPUT_VARIABLE version OUTPUT_STRIP_TRAILING_WHITESPACE
                RESULT_VARIABLE rc ERROR_QUIET)
if(NOT rc EQUAL 0 OR NOT version)
  set(version "unknown")
endif()
set(text "// Generated at build time by cmake/version.cmake: the commit built.\n#include <string>\n\nnamespace formica::internal {\nstd::string BuiltVersion() { return \"${version}\"; }\n}  // namespace formica::internal\n")
set(old "")
if(EXISTS ${OUT})
  file(READ ${OUT} old)
endif()
if(NOT old STREQUAL text)
  file(WRITE ${OUT} "${text}")
endif()
