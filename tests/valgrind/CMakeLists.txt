# A short render under valgrind's memcheck (tests/valgrind/run_valgrind.sh). ASan and memcheck
# cannot share a process, so a sanitized build runs the vkmorph of VKMORPH_PLAIN_BUILD (the
# unsanitized build/, tests/CMakeLists.txt), and has no valgrind test without one.
if(VKMORPH_PLAIN_VKMORPH)
    set(vkmorph_valgrind_binary ${VKMORPH_PLAIN_VKMORPH})
elseif(VKMORPH_SANITIZED)
    return()
else()
    set(vkmorph_valgrind_binary $<TARGET_FILE:vkmorph>)
endif()
find_program(VKMORPH_BASH bash REQUIRED)
find_program(VKMORPH_VALGRIND valgrind)
if(NOT VKMORPH_VALGRIND)
    message(STATUS "valgrind not found (Debian package valgrind): no valgrind test")
    return()
endif()
add_test(NAME valgrind.renderShortAnimation
    COMMAND ${VKMORPH_BASH} ${CMAKE_CURRENT_SOURCE_DIR}/run_valgrind.sh ${VKMORPH_VALGRIND}
        ${vkmorph_valgrind_binary} ${CMAKE_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/out)
# 77: no Vulkan device outside CI (see the script).
set_tests_properties(valgrind.renderShortAnimation PROPERTIES
    LABELS "gpu;valgrind" TIMEOUT 600 SKIP_RETURN_CODE 77)
