# Writes OUTPUT, a header that defines CELLO_GIT_REVISION as the source
# tree's current commit (git rev-parse --short HEAD, "unknown" outside a
# git checkout), at every build, but rewrites it only when the revision has
# changed: version.cc is then compiled again exactly when the commit is
# another, and a binary names the commit it was built from, not the one
# CMake was configured at.
#   cmake -DSOURCE_DIR=... -DOUTPUT=... -P write_git_revision.cmake
execute_process(
  COMMAND git rev-parse --short HEAD
  WORKING_DIRECTORY ${SOURCE_DIR}
  OUTPUT_VARIABLE revision
  OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
if(NOT revision)
  set(revision "unknown")
endif()
set(text "#define CELLO_GIT_REVISION \"${revision}\"\n")
set(old "")
if(EXISTS ${OUTPUT})
  file(READ ${OUTPUT} old)
endif()
if(NOT old STREQUAL text)
  file(WRITE ${OUTPUT} "${text}")
endif()
