# Runs one command and checks its exit code exactly (CTest's WILL_FAIL only checks "nonzero"),
# and optionally what it printed and wrote. Usage (from cli_tests.cmake):
#
#   cmake -DEXE=<program> -DARGS=<arg1|arg2|...> -DEXPECT_EXIT=<code>
#         [-DSTDERR_REGEX=<regex>] [-DSTDOUT_REGEX=<regex>] [-DSTDOUT_FILE=<path>]
#         [-DCLEAN_DIR=<dir>] [-DEXPECT_FILES=<path1|path2|...>] -P expect_exit.cmake
#
# ARGS and EXPECT_FILES separate their elements with '|' because ';' cannot pass through
# add_test. STDOUT_FILE receives the command's standard output (e.g. an example config for a
# later test). CLEAN_DIR is removed before the run, so that stale outputs cannot satisfy
# EXPECT_FILES.
cmake_minimum_required(VERSION 3.18)

foreach(required EXE EXPECT_EXIT)
  if(NOT DEFINED ${required})
    message(FATAL_ERROR "expect_exit.cmake: -D${required}=... is required")
  endif()
endforeach()

string(REPLACE "|" ";" args "${ARGS}")
if(DEFINED CLEAN_DIR AND NOT CLEAN_DIR STREQUAL "")
  file(REMOVE_RECURSE "${CLEAN_DIR}")
endif()

execute_process(
  COMMAND "${EXE}" ${args}
  RESULT_VARIABLE exit_code
  OUTPUT_VARIABLE stdout
  ERROR_VARIABLE stderr
  TIMEOUT 120)

string(REPLACE ";" " " shown "${args}")
message(STATUS "command: ${EXE} ${shown}")
message(STATUS "exit code: ${exit_code} (expected ${EXPECT_EXIT})")
message(STATUS "stdout:\n${stdout}")
message(STATUS "stderr:\n${stderr}")

if(NOT "${exit_code}" STREQUAL "${EXPECT_EXIT}")
  message(FATAL_ERROR "exit code was '${exit_code}', expected ${EXPECT_EXIT}")
endif()
if(DEFINED STDERR_REGEX AND NOT stderr MATCHES "${STDERR_REGEX}")
  message(FATAL_ERROR "stderr does not match the regular expression '${STDERR_REGEX}'")
endif()
if(DEFINED STDOUT_REGEX AND NOT stdout MATCHES "${STDOUT_REGEX}")
  message(FATAL_ERROR "stdout does not match the regular expression '${STDOUT_REGEX}'")
endif()
if(DEFINED STDOUT_FILE AND NOT STDOUT_FILE STREQUAL "")
  file(WRITE "${STDOUT_FILE}" "${stdout}")
endif()
if(DEFINED EXPECT_FILES AND NOT EXPECT_FILES STREQUAL "")
  string(REPLACE "|" ";" expected_files "${EXPECT_FILES}")
  foreach(f IN LISTS expected_files)
    if(NOT EXISTS "${f}")
      message(FATAL_ERROR "expected output file '${f}' was not written")
    endif()
  endforeach()
endif()
