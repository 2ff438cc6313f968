# Fails unless doc/parameters.md is exactly what `cello --print-parameters md`
# prints. Regenerate with: build/cello --print-parameters md > doc/parameters.md
execute_process(COMMAND ${CELLO} --print-parameters md
                OUTPUT_FILE ${ACTUAL} RESULT_VARIABLE status)
if(NOT status EQUAL 0)
  message(FATAL_ERROR "cello --print-parameters md failed (${status})")
endif()
execute_process(COMMAND ${CMAKE_COMMAND} -E compare_files ${EXPECTED} ${ACTUAL}
                RESULT_VARIABLE different)
if(different)
  message(FATAL_ERROR "${EXPECTED} is out of date; regenerate it with\n"
                      "  build/cello --print-parameters md > doc/parameters.md")
endif()
