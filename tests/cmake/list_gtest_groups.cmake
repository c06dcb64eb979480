# Run after a test executable is linked (see vkmorph_test in tests/CMakeLists.txt): lists its
# tests (--gtest_list_tests) and writes OUT, a CTest script with one add_test per group of tests.
# A group is a test suite, cut into runs of at most GROUP_SIZE tests so that -j2 keeps both cores
# busy. Each group runs in one process (--gtest_filter), so process start-up (the sanitizer
# runtime, the Vulkan loader and its layers, lavapipe) is paid once per group, not once per test.
# A suite that fits in one group is named after itself ("CpuMorphTest"); a longer one is cut into
# "Suite#1", "Suite#2", ...; with GROUP_SIZE 1 each test is its own group, named as the test.
#
#   cmake -DEXE=... -DOUT=... -DGROUP_SIZE=N -DLABELS=a,b -DTIMEOUT=s -DWORKDIR=... -P this
foreach(var EXE OUT GROUP_SIZE TIMEOUT WORKDIR)
    if(NOT DEFINED ${var})
        message(FATAL_ERROR "list_gtest_groups.cmake: ${var} is not set")
    endif()
endforeach()

execute_process(COMMAND "${EXE}" --gtest_list_tests
    OUTPUT_VARIABLE listing ERROR_VARIABLE listing_err RESULT_VARIABLE status
    TIMEOUT 60)
if(NOT status EQUAL 0)
    message(FATAL_ERROR "${EXE} --gtest_list_tests failed (${status}): ${listing}${listing_err}")
endif()

# The listing: "Suite." lines (a value-parameterized suite reads "Prefix/Suite."), then one
# indented line per test ("  name" or "  name/param  # GetParam() = ...").
string(REPLACE ";" "\\;" listing "${listing}")
string(REPLACE "\n" ";" lines "${listing}")
set(suites "")
foreach(line IN LISTS lines)
    if(line MATCHES "^([^ #][^ ]*)\\.[ ]*(#.*)?$")
        set(suite "${CMAKE_MATCH_1}")
        list(LENGTH suites index)
        list(APPEND suites "${suite}")
        set(tests_${index} "")
    elseif(line MATCHES "^  ([^ ]+)")
        list(APPEND tests_${index} "${suite}.${CMAKE_MATCH_1}")
    endif()
endforeach()
list(LENGTH suites suite_count)
if(suite_count EQUAL 0)
    message(FATAL_ERROR "${EXE} lists no tests")
endif()

string(REPLACE "," ";" LABELS "${LABELS}")
include(${CMAKE_CURRENT_LIST_DIR}/gtest_skip_pattern.cmake)
set(script "# Written by tests/cmake/list_gtest_groups.cmake from ${EXE} --gtest_list_tests\n")
math(EXPR last_suite "${suite_count} - 1")
foreach(index RANGE ${last_suite})
    list(GET suites ${index} suite)
    list(LENGTH tests_${index} test_count)
    set(part 0)
    set(begin 0)
    while(begin LESS test_count)
        math(EXPR part "${part} + 1")
        list(SUBLIST tests_${index} ${begin} ${GROUP_SIZE} group)
        math(EXPR begin "${begin} + ${GROUP_SIZE}")
        list(JOIN group ":" filter)
        if(GROUP_SIZE EQUAL 1)
            set(name "${filter}")
        elseif(test_count GREATER GROUP_SIZE)
            set(name "${suite}#${part}")
        else()
            set(name "${suite}")
        endif()
        string(APPEND script
            "add_test([==[${name}]==] [==[${EXE}]==] [==[--gtest_filter=${filter}]==])\n"
            "set_tests_properties([==[${name}]==] PROPERTIES WORKING_DIRECTORY [==[${WORKDIR}]==]"
            " TIMEOUT ${TIMEOUT} LABELS [==[${LABELS}]==]"
            " SKIP_REGULAR_EXPRESSION [==[${VKMORPH_GTEST_ALL_SKIPPED}]==])\n")
    endwhile()
endforeach()
file(WRITE "${OUT}" "${script}")
