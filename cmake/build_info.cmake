# Writes OUT, a source file defining graindem_programs::git_commit(), with the
# commit the programs are built from (`git describe --always --dirty`), or
# "unknown" outside a git checkout. Run at every build (cmake -P); the file is
# rewritten only when the commit changes, so nothing else recompiles.
#   cmake -DSOURCE_DIR=... -DOUT=.../build_info.cpp -P build_info.cmake
set(_commit "unknown")
find_package(Git QUIET)
if(GIT_FOUND AND EXISTS "${SOURCE_DIR}/.git")
  execute_process(COMMAND "${GIT_EXECUTABLE}" -C "${SOURCE_DIR}" describe --always --dirty --abbrev=12
                  OUTPUT_VARIABLE _described RESULT_VARIABLE _status ERROR_QUIET OUTPUT_STRIP_TRAILING_WHITESPACE)
  if(_status EQUAL 0 AND NOT _described STREQUAL "")
    set(_commit "${_described}")
  endif()
endif()
set(_text "// written by cmake/build_info.cmake at build time\nnamespace graindem_programs {\nconst char* git_commit() { return \"${_commit}\"; }\n}  // namespace graindem_programs\n")
if(EXISTS "${OUT}")
  file(READ "${OUT}" _old)
else()
  set(_old "")
endif()
if(NOT _old STREQUAL _text)
  file(WRITE "${OUT}" "${_text}")
endif()
