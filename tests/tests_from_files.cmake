# Tests registered from metadata in the files themselves: the test scripts
# (a header of comment lines) and the bad-input cases (comment lines at the
# end of a scene file in tests/cli/bad/, or a case file in
# tests/cli/bad/cases/). tests/CMakeLists.txt calls cello_tests_from_scripts()
# and cello_bad_input_cases(); editing a file's metadata reconfigures.
#
# Metadata lines. In a script: the comment lines right after its first line
# (#!/usr/bin/python3), up to the first line that is not a comment. In a
# scene file or a case file: the comment lines after its last line that is
# neither a comment nor empty (a case file is all comments). Each line is
#   # KEY: VALUE     KEY is lowercase words
#   #   MORE         two or more spaces after '#': continues the value above
#                    (joined with one space)
#   # FLAG           lowercase words alone: a key whose value is TRUE
#   # Other text     anything else (a capital, a quote): a free comment
# A test begins at its test line: '# ctest: NAME ARGUMENTS...' in a script,
# '# case: NAME' in a bad-input case. Keys before a file's first test line
# are shared by all its tests; a key after a test line is that test's
# (overriding a shared one). An unknown key stops the configuration.
#
# Test properties (either kind):
#   labels: A B            LABELS (separated by spaces)
#   processors: N          PROCESSORS
#   run serial             RUN_SERIAL TRUE
#   environment: A=1 B=2   ENVIRONMENT
#   skip return code: 77   SKIP_RETURN_CODE
#   fixtures setup: F, fixtures required: F, resource lock: R,
#   working directory: D, pass regular expression: R, timeout: S
#
# A script's test runs ${CELLO_PYTHON} SCRIPT ARGUMENTS..., the arguments
# split as a shell would (quotes group words) and written out in full:
# '--cello @CELLO@', '--output @BINARY@/...' and all.
#
# A bad-input case runs tests/cli/expect_error.py: cello (after the
# launcher, if any) with the arguments must exit with the status, print the
# error on its one 'cello: error:' line and create no output directory:
#   case: NAME             the test's name (bad_input.something)
#   arguments: ARGS...     cello's arguments; in a scene file, the file
#   error: TEXT            the part of the error line expected, exactly
#   status: N              the exit status expected (1 when not given)
#   no output option       the arguments name their own --output (the case
#                          tested): expect_error.py adds none
#   launcher: WORDS...     words before cello (mpirun -np 2)
#   output: DIR            the output directory expect_error.py gives and
#                          checks, under @BINARY@/bad-input-output/ (when
#                          not given, NAME without its first part)
#   labels: unit           when not given
#   table row: N, why: TEXT   a row of the table "Values that are refused,
#                          and why" of doc/stability.md (in the order of N;
#                          tests/cli/refused_values.py makes the table)
#
# Placeholders, in arguments, errors and property values:
#   @SOURCE@  the source tree          @TESTS@   tests/ in it
#   @BAD@     tests/cli/bad            @BINARY@  tests/ in the build tree
#   @CELLO@   the cello executable     @PY@      ${CELLO_PYTHON}
#   @MPIRUN@  ${CELLO_MPIRUN}
#   @REPEAT:C:N@     the character C N times (a 100,000-digit number)
#   @SPARSE:NAME:SIZE@   @BINARY@/NAME, made at configure time as a sparse
#                    file of SIZE (truncate -s SIZE: a 17M scene file)
#
# Examples. The first lines of tests/scenes/mpi_same_field.py:
#   #!/usr/bin/python3
#   # ctest: mpi.same_field_on_two_ranks --cello @CELLO@ --mpirun @MPIRUN@
#   #   --prm @SOURCE@/prms/field-point-source.prm --output @BINARY@/scene-output/mpi
#   # labels: mpi
#   # processors: 2
# The end of tests/cli/bad/duplicate_entry.prm (a case at the end of its
# scene file keeps the lines the error names where they are):
#   # case: bad_input.entry_set_twice
#   # error: duplicate_entry.prm:4: entry 'Scene/End time' is set again (first at line 3)
#   # table row: 12
#   # why: the last value would win silently; an include and a --set may still
#   #   override
# tests/cli/bad/cases/threads_out_of_range.case:
#   # case: bad_input.threads_out_of_range
#   # arguments: --threads 0 @SOURCE@/prms/demo.prm
#   # error: --threads 0: expected a whole number from 1 to 1024

set(_CELLO_TEST_PROPERTIES
  labels LABELS processors PROCESSORS run_serial RUN_SERIAL
  environment ENVIRONMENT skip_return_code SKIP_RETURN_CODE
  fixtures_setup FIXTURES_SETUP fixtures_required FIXTURES_REQUIRED
  resource_lock RESOURCE_LOCK working_directory WORKING_DIRECTORY
  pass_regular_expression PASS_REGULAR_EXPRESSION timeout TIMEOUT)
# Properties whose value is a list (written separated by spaces).
set(_CELLO_LIST_PROPERTIES LABELS ENVIRONMENT FIXTURES_SETUP FIXTURES_REQUIRED
  RESOURCE_LOCK)
set(_CELLO_SCRIPT_KEYS ctest)
set(_CELLO_CASE_KEYS case arguments error status no_output_option launcher output
  why table_row)
set(_CELLO_FLAGS run_serial no_output_option)

# Lines are kept in CMake lists with the characters lists mangle (';', '\',
# and '[' ']', which would join list elements) replaced by markers.
macro(_cello_escape var)
  string(REPLACE "\\" "<cello-bs>" ${var} "${${var}}")
  string(REPLACE ";" "<cello-sc>" ${var} "${${var}}")
  string(REPLACE "[" "<cello-lb>" ${var} "${${var}}")
  string(REPLACE "]" "<cello-rb>" ${var} "${${var}}")
endmacro()
macro(_cello_unescape var)
  string(REPLACE "<cello-rb>" "]" ${var} "${${var}}")
  string(REPLACE "<cello-lb>" "[" ${var} "${${var}}")
  string(REPLACE "<cello-sc>" ";" ${var} "${${var}}")
  string(REPLACE "<cello-bs>" "\\" ${var} "${${var}}")
endmacro()

# _cello_expand(VAR): the placeholders of VAR's (unescaped) value replaced.
function(_cello_expand var)
  set(text "${${var}}")
  while(text MATCHES "@REPEAT:(.):([0-9]+)@")
    string(REPEAT "${CMAKE_MATCH_1}" ${CMAKE_MATCH_2} repeated)
    string(REPLACE "${CMAKE_MATCH_0}" "${repeated}" text "${text}")
  endwhile()
  while(text MATCHES "@SPARSE:([^:@]+):([0-9]+[KMG]?)@")
    set(path ${CMAKE_CURRENT_BINARY_DIR}/${CMAKE_MATCH_1})
    execute_process(COMMAND truncate -s ${CMAKE_MATCH_2} ${path}
                    RESULT_VARIABLE status)
    if(NOT status EQUAL 0)
      message(FATAL_ERROR "truncate -s ${CMAKE_MATCH_2} ${path} failed")
    endif()
    string(REPLACE "${CMAKE_MATCH_0}" "${path}" text "${text}")
  endwhile()
  foreach(pair "SOURCE=${CMAKE_SOURCE_DIR}" "TESTS=${CMAKE_CURRENT_SOURCE_DIR}"
          "BAD=${CMAKE_CURRENT_SOURCE_DIR}/cli/bad" "BINARY=${CMAKE_CURRENT_BINARY_DIR}"
          "CELLO=$<TARGET_FILE:cello>" "PY=${CELLO_PYTHON}" "MPIRUN=${CELLO_MPIRUN}")
    string(REGEX MATCH "^([A-Z]+)=(.*)$" _ "${pair}")
    string(REPLACE "@${CMAKE_MATCH_1}@" "${CMAKE_MATCH_2}" text "${text}")
  endforeach()
  if(text MATCHES "@[A-Z_]+(:[^@]*)?@")
    message(FATAL_ERROR "${_cello_file}: unknown placeholder ${CMAKE_MATCH_0}")
  endif()
  set(${var} "${text}" PARENT_SCOPE)
endfunction()

# _cello_words(VAR TEXT): TEXT (escaped) split as a shell would, each word
# expanded and written as a bracket argument: ' [==[word]==]...' in VAR.
function(_cello_words var text)
  separate_arguments(words UNIX_COMMAND "${text}")
  set(out "")
  foreach(word IN LISTS words)
    _cello_unescape(word)
    _cello_expand(word)
    string(APPEND out " [==[${word}]==]")
  endforeach()
  set(${var} "${out}" PARENT_SCOPE)
endfunction()

# _cello_read(FILE BLOCK KEYS): parses FILE's metadata (BLOCK: 'header' or
# 'trailing'; KEYS: the keys allowed besides the properties, the first of
# them the test line's) into the caller's variables _cello_count (the
# number of tests) and _cello_<i>_<key> (i = 0: shared), values escaped.
macro(_cello_read file block keys)
  set(_cello_file ${file})
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${file})
  file(READ ${file} _cello_text)
  _cello_escape(_cello_text)
  string(REPLACE "\n" ";" _cello_lines "${_cello_text}")
  set(_cello_block "")
  set(_cello_first TRUE)
  foreach(_cello_line IN LISTS _cello_lines)
    if("${block}" STREQUAL "header")
      if(_cello_first AND _cello_line MATCHES "^#!")
        set(_cello_first FALSE)
        continue()
      endif()
      if(NOT _cello_line MATCHES "^#")
        break()
      endif()
      list(APPEND _cello_block "${_cello_line}")
    elseif(_cello_line MATCHES "^#")
      list(APPEND _cello_block "${_cello_line}")
    elseif(NOT _cello_line STREQUAL "")
      set(_cello_block "")
    endif()
    set(_cello_first FALSE)
  endforeach()
  set(_cello_keys ${keys})
  list(GET _cello_keys 0 _cello_test_key)
  list(APPEND _cello_keys ${_CELLO_TEST_PROPERTIES})
  set(_cello_count 0)
  set(_cello_last "")
  foreach(_cello_line IN LISTS _cello_block)
    if(_cello_line MATCHES "^#  +(.*)$")
      if(_cello_last STREQUAL "")
        message(FATAL_ERROR "${file}: '${_cello_line}' continues no key")
      endif()
      string(APPEND ${_cello_last} " ${CMAKE_MATCH_1}")
      continue()
    endif()
    if(_cello_line MATCHES "^# ([a-z][a-z ]*[a-z]): *(.*)$")
      set(_cello_value "${CMAKE_MATCH_2}")
      string(REPLACE " " "_" _cello_key "${CMAKE_MATCH_1}")
    elseif(_cello_line MATCHES "^# ([a-z][a-z ]*[a-z])$")
      string(REPLACE " " "_" _cello_key "${CMAKE_MATCH_1}")
      set(_cello_value TRUE)
      if(NOT _cello_key IN_LIST _CELLO_FLAGS)
        message(FATAL_ERROR "${file}: '${_cello_line}': unknown flag")
      endif()
    else()
      set(_cello_last "")  # a free comment
      continue()
    endif()
    if(NOT _cello_key IN_LIST _cello_keys)
      message(FATAL_ERROR "${file}: '${_cello_line}': unknown key")
    endif()
    if(_cello_key STREQUAL _cello_test_key)
      math(EXPR _cello_count "${_cello_count} + 1")
    endif()
    set(_cello_last _cello_${_cello_count}_${_cello_key})
    set(${_cello_last} "${_cello_value}")
  endforeach()
endmacro()

# _cello_get(VAR I KEY DEFAULT): test I's value of KEY, else the shared one,
# else DEFAULT.
macro(_cello_get var i key default)
  if(DEFINED _cello_${i}_${key})
    set(${var} "${_cello_${i}_${key}}")
  elseif(DEFINED _cello_0_${key})
    set(${var} "${_cello_0_${key}}")
  else()
    set(${var} "${default}")
  endif()
endmacro()

# _cello_add(I NAME COMMAND_WORDS DEFAULT_LABELS): registers test I.
function(_cello_add i name command default_labels)
  set(_cello_code "add_test(NAME [==[${name}]==] COMMAND${command})\n")
  set(_cello_properties "")
  foreach(_cello_key ${_CELLO_TEST_PROPERTIES})
    if(_cello_key MATCHES "^[a-z_]+$")
      set(_cello_pkey ${_cello_key})
      continue()
    endif()
    set(_cello_default "")
    if(_cello_key STREQUAL "LABELS")
      set(_cello_default "${default_labels}")
    endif()
    _cello_get(_cello_value ${i} ${_cello_pkey} "${_cello_default}")
    if(_cello_value STREQUAL "")
      if(_cello_key STREQUAL "LABELS")
        # Most likely a file's shared '# labels:' line written after its
        # first test line, where it is that test's alone.
        message(FATAL_ERROR "${_cello_file}: test ${name} has no labels")
      endif()
      continue()
    endif()
    if(_cello_key IN_LIST _CELLO_LIST_PROPERTIES)
      separate_arguments(_cello_value UNIX_COMMAND "${_cello_value}")
      list(JOIN _cello_value "<cello-sc>" _cello_value)
    endif()
    _cello_unescape(_cello_value)
    _cello_expand(_cello_value)
    string(APPEND _cello_properties " ${_cello_key} [==[${_cello_value}]==]")
  endforeach()
  if(NOT _cello_properties STREQUAL "")
    string(APPEND _cello_code
      "set_tests_properties([==[${name}]==] PROPERTIES${_cello_properties})\n")
  endif()
  cmake_language(EVAL CODE "${_cello_code}")
endfunction()

# The tests of the scripts FILES...: one per '# ctest:' line.
function(cello_tests_from_scripts)
  foreach(script ${ARGN})
    _cello_script(${script})
  endforeach()
endfunction()
function(_cello_script script)
  _cello_read(${script} header "${_CELLO_SCRIPT_KEYS}")
  if(DEFINED _cello_0_ctest)
    message(FATAL_ERROR "${script}: a '# ctest:' line is a test, not a shared key")
  endif()
  if(_cello_count EQUAL 0)
    return()
  endif()
  foreach(i RANGE 1 ${_cello_count})
    if(NOT _cello_${i}_ctest MATCHES "^([^ ]+) *(.*)$")
      message(FATAL_ERROR "${script}: '# ctest: ${_cello_${i}_ctest}': no test name")
    endif()
    set(name ${CMAKE_MATCH_1})
    _cello_words(words "${CMAKE_MATCH_2}")
    _cello_add(${i} ${name} " [==[${CELLO_PYTHON}]==] [==[${script}]==]${words}" "")
  endforeach()
endfunction()

# The bad-input cases of FILES... (scene files, whose cases run the file
# itself unless they name their arguments, and case files).
function(cello_bad_input_cases)
  foreach(file ${ARGN})
    _cello_cases(${file})
  endforeach()
endfunction()
function(_cello_cases file)
  _cello_read(${file} trailing "${_CELLO_CASE_KEYS}")
  if(DEFINED _cello_0_case)
    message(FATAL_ERROR "${file}: a '# case:' line is a test, not a shared key")
  endif()
  if(_cello_count EQUAL 0)
    return()
  endif()
  foreach(i RANGE 1 ${_cello_count})
    set(name "${_cello_${i}_case}")
    if(name STREQUAL "" OR name MATCHES " ")
      message(FATAL_ERROR "${file}: '# case: ${name}' is not a test name")
    endif()
    _cello_get(error ${i} error "")
    if(error STREQUAL "")
      message(FATAL_ERROR "${file}: case ${name} has no '# error:' line")
    endif()
    _cello_unescape(error)
    _cello_expand(error)
    _cello_get(status ${i} status 1)
    string(REGEX REPLACE "^[^.]*\\." "" short "${name}")
    _cello_get(output ${i} output "${short}")
    if(file MATCHES "\\.case$")
      _cello_get(arguments ${i} arguments "")
    else()
      _cello_get(arguments ${i} arguments "${file}")
    endif()
    _cello_get(launcher ${i} launcher "")
    _cello_words(arguments "${arguments}")
    _cello_words(launcher "${launcher}")
    set(command " [==[${CELLO_PYTHON}]==] [==[${CMAKE_CURRENT_SOURCE_DIR}/cli/expect_error.py]==]")
    string(APPEND command " --status [==[${status}]==] --fragment [==[${error}]==]")
    _cello_get(own_output ${i} no_output_option FALSE)
    if(own_output)
      string(APPEND command " --no-output-option")
    endif()
    string(APPEND command
      " --output [==[${CMAKE_CURRENT_BINARY_DIR}/bad-input-output/${output}]==] --"
      "${launcher} [==[$<TARGET_FILE:cello>]==]${arguments}")
    _cello_add(${i} ${name} "${command}" unit)
  endforeach()
endfunction()
