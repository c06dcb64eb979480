# The real binary: usage errors need no device; the rest run on one (and carry the gpu label).
vkmorph_test(cli_tests SOURCES cli_usage_test.cpp cli_diff_test.cpp cli_messages_test.cpp cli_help_test.cpp LIBS morph_io LABELS cli)
vkmorph_test(cli_gpu_tests SOURCES cli_gpu_test.cpp cli_gltf_test.cpp cli_fault_test.cpp cli_matrix_test.cpp cli_readme_test.cpp cli_camera_test.cpp cli_bench_test.cpp cli_output_test.cpp cli_export_attributes_test.cpp cli_skin_test.cpp cli_install_test.cpp cli_defaults_test.cpp cli_interrupt_test.cpp LIBS morph_vk morph_io GIF::GIF nlohmann_json::nlohmann_json LABELS gpu GROUP_SIZE 1)
# tools/gltf_writer.h: big glTF files written by the tests.
target_include_directories(cli_gpu_tests PRIVATE ${CMAKE_SOURCE_DIR})
# `view` in a window on an Xvfb server the tests start (tests/cli/xvfb_support.h).
vkmorph_test(cli_view_tests SOURCES cli_view_test.cpp view_camera_test.cpp LIBS morph_view LABELS gpu GROUP_SIZE 1)
# tools/gltf_writer.h: the generated glTF of animated_camera_gltf.h.
target_include_directories(cli_gpu_tests PRIVATE ${CMAKE_SOURCE_DIR})
target_include_directories(cli_view_tests PRIVATE ${CMAKE_SOURCE_DIR})
# The install test installs the build tree it runs in, man page included, and packs it.
add_dependencies(cli_gpu_tests vkmorph_man_page)
target_compile_definitions(cli_gpu_tests PRIVATE VKMORPH_CMAKE="${CMAKE_COMMAND}"
    VKMORPH_CPACK="${CMAKE_CPACK_COMMAND}")
# VKMORPH_PLAIN_EXE: the unsanitized binary (tests/CMakeLists.txt), for the host-memory peak and
# the tests that repeat the command line in every combination (cli_support.h, mExe).
if(VKMORPH_PLAIN_VKMORPH)
    set(vkmorph_plain_exe ${VKMORPH_PLAIN_VKMORPH})
else()
    set(vkmorph_plain_exe $<TARGET_FILE:vkmorph>)
endif()
foreach(target cli_tests cli_gpu_tests cli_view_tests)
    target_compile_definitions(${target} PRIVATE VKMORPH_EXE="$<TARGET_FILE:vkmorph>"
        VKMORPH_PLAIN_EXE="${vkmorph_plain_exe}")
    add_dependencies(${target} vkmorph)
endforeach()
