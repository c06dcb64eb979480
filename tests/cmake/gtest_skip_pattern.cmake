# VKMORPH_GTEST_ALL_SKIPPED: the output of a gtest run in which every test was skipped (no Vulkan
# device outside CI), for CTest's SKIP_REGULAR_EXPRESSION (list_gtest_groups.cmake). gtest's
# summary then ends with "[  PASSED  ] 0 tests." and the list of skipped tests, and nothing after
# it. A skip takes precedence over the exit status in CTest, so the pattern must not match a run
# whose tests failed: its summary also says "[  PASSED  ] 0 tests.", then lists them as FAILED
# (after any skipped ones), which the anchored list excludes. check_gtest_skip_pattern.cmake
# holds the cases.
set(nl "\n")
set(VKMORPH_GTEST_ALL_SKIPPED
    "\\[  PASSED  \\] 0 tests\\.${nl}\\[  SKIPPED \\] [0-9]+ tests?, listed below:${nl}")
string(APPEND VKMORPH_GTEST_ALL_SKIPPED "(\\[  SKIPPED \\] [^${nl}]*${nl})+$")
