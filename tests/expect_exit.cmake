# Runs a command and asserts its exact exit status (never just "non-zero": a crash is not an
# error message), and optionally that its output matches a regular expression.
#   cmake -DEXPECT=<status> -DCMD="<exe>|<arg>|<arg>..." [-DMATCH=<regex>] -P expect_exit.cmake
# Arguments are separated by "|" (a CMake list would be split by add_test).
string(REPLACE "|" ";" command "${CMD}")
execute_process(COMMAND ${command} RESULT_VARIABLE status OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT "${status}" STREQUAL "${EXPECT}")
  message(FATAL_ERROR "exit status '${status}', expected ${EXPECT}:\n${out}${err}")
endif()
if(DEFINED MATCH AND NOT "${out}${err}" MATCHES "${MATCH}")
  message(FATAL_ERROR "output does not match '${MATCH}':\n${out}${err}")
endif()
