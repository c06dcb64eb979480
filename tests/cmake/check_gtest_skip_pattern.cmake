# cmake -P: VKMORPH_GTEST_ALL_SKIPPED (gtest_skip_pattern.cmake) against gtest summaries: a run
# whose tests were all skipped is a skip; one whose tests all failed, failed and skipped, or
# passed and skipped is not, so CTest still reports the failure or the pass.
cmake_minimum_required(VERSION 3.16)
include(${CMAKE_CURRENT_LIST_DIR}/gtest_skip_pattern.cmake)
set(head "[==========] 2 tests from 1 test suite ran. (3 ms total)\n")
set(skipped "${head}[  PASSED  ] 0 tests.\n[  SKIPPED ] 2 tests, listed below:\n"
    "[  SKIPPED ] A.b\n[  SKIPPED ] A.c\n")
set(failed "${head}[  PASSED  ] 0 tests.\n[  FAILED  ] 2 tests, listed below:\n"
    "[  FAILED  ] A.b\n[  FAILED  ] A.c\n\n 2 FAILED TESTS\n")
set(mixed "${head}[  PASSED  ] 0 tests.\n[  SKIPPED ] 1 test, listed below:\n[  SKIPPED ] A.b\n"
    "[  FAILED  ] 1 test, listed below:\n[  FAILED  ] A.c\n\n 1 FAILED TEST\n")
set(passed "${head}[  PASSED  ] 1 test.\n[  SKIPPED ] 1 test, listed below:\n[  SKIPPED ] A.b\n")
foreach(case skipped failed mixed passed)
    string(JOIN "" text ${${case}})
    if(text MATCHES "${VKMORPH_GTEST_ALL_SKIPPED}")
        set(skip TRUE)
    else()
        set(skip FALSE)
    endif()
    if(case STREQUAL "skipped" AND NOT skip)
        message(FATAL_ERROR "a run whose tests were all skipped is not reported as a skip")
    elseif(NOT case STREQUAL "skipped" AND skip)
        message(FATAL_ERROR "a run whose tests ${case} would be reported as a skip")
    endif()
endforeach()
message(STATUS "the skip pattern matches only a run whose every test was skipped")
