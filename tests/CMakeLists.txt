find_package(GTest REQUIRED)

# Sanitizer builds (tools/sanitized_build.sh set the flags): the corpus bounds memory with ASan's
# limits instead of `ulimit -v`, the leak canary is built, and the valgrind test runs the
# unsanitized VKMORPH_PLAIN_VKMORPH.
set(VKMORPH_SANITIZED OFF)
set(VKMORPH_ADDRESS_SANITIZED OFF)
if(CMAKE_CXX_FLAGS MATCHES "-fsanitize=")
    set(VKMORPH_SANITIZED ON)
endif()
if(CMAKE_CXX_FLAGS MATCHES "-fsanitize=[a-z,-]*address")
    set(VKMORPH_ADDRESS_SANITIZED ON)
endif()
# Options for the test sources only, not the libraries they test. tools/sanitized_build.sh sets
# -O0: test code is mostly assertions, and compiling it unoptimized halves the sanitized build's
# test compile time while the libraries under test stay at the build's -O1.
set(VKMORPH_TEST_COMPILE_OPTIONS "" CACHE STRING "Extra compile options for test sources")
# An unsanitized build beside a sanitized one (tools/sanitized_build.sh names build/), for the
# three tests that cannot run sanitized: valgrind's memcheck runs its vkmorph (memcheck and ASan
# cannot share a process), the host-memory test measures its vkmorph's peak (the memory a user
# sees, not ASan's shadow and quarantine), and the frame-allocation test runs its
# gpu_allocation_tests (its counting operator new cannot replace ASan's). tools/test.sh builds
# both targets there. Empty: the build's own.
set(VKMORPH_PLAIN_BUILD "" CACHE PATH "An unsanitized build tree for a sanitized build's tests")
if(VKMORPH_PLAIN_BUILD)
    set(VKMORPH_PLAIN_VKMORPH ${VKMORPH_PLAIN_BUILD}/vkmorph)
else()
    set(VKMORPH_PLAIN_VKMORPH "")
endif()

# The headers nearly every test includes, parsed once per test executable instead of once per
# source file: in clang builds, where the suite's tests are built (build-san/). GCC 12 at -O2
# with this header precompiled reports a false -Warray-bounds inside std::string's operator+
# (a known false positive of GCC 12), so gcc builds go without.
set(VKMORPH_TEST_PRECOMPILED_HEADERS
    <gtest/gtest.h> <algorithm> <cmath> <cstdint> <filesystem> <fstream> <map> <memory>
    <optional> <set> <sstream> <string> <vector> <glm/glm.hpp>)

# A test executable, and its CTest tests: one per group of at most GROUP_SIZE tests of a suite,
# run in one process (tests/cmake/list_gtest_groups.cmake, run after each link, as
# gtest_discover_tests would). GROUP_SIZE 1 gives one CTest test per test, for executables whose
# tests each start child processes (the CLI tests), where grouping saves nothing and costs
# parallelism.
function(vkmorph_test name)
    cmake_parse_arguments(T "" "GROUP_SIZE;TIMEOUT" "SOURCES;LIBS;LABELS" ${ARGN})
    if(NOT T_GROUP_SIZE)
        set(T_GROUP_SIZE 10)
    endif()
    if(NOT T_TIMEOUT)
        set(T_TIMEOUT 600)
    endif()
    add_executable(${name} ${T_SOURCES})
    target_compile_options(${name} PRIVATE ${VKMORPH_WARNINGS} ${VKMORPH_TEST_COMPILE_OPTIONS})
    if(CMAKE_CXX_COMPILER_ID MATCHES "Clang")
        target_precompile_headers(${name} PRIVATE ${VKMORPH_TEST_PRECOMPILED_HEADERS})
    endif()
    target_include_directories(${name} PRIVATE ${CMAKE_SOURCE_DIR}/tests)
    target_compile_definitions(${name} PRIVATE
        VKMORPH_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
        VKMORPH_BINARY_DIR="${CMAKE_BINARY_DIR}")
    target_link_libraries(${name} PRIVATE ${T_LIBS} GTest::gtest GTest::gtest_main)
    set(groups ${CMAKE_CURRENT_BINARY_DIR}/${name}_groups.cmake)
    string(REPLACE ";" "," labels "${T_LABELS}")
    # Relinked (and so its groups rewritten) when the scripts that write them change too.
    set_property(TARGET ${name} APPEND PROPERTY LINK_DEPENDS
        ${CMAKE_SOURCE_DIR}/tests/cmake/list_gtest_groups.cmake
        ${CMAKE_SOURCE_DIR}/tests/cmake/gtest_skip_pattern.cmake)
    add_custom_command(TARGET ${name} POST_BUILD
        COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:${name}> -DOUT=${groups}
            -DGROUP_SIZE=${T_GROUP_SIZE} -DLABELS=${labels} -DTIMEOUT=${T_TIMEOUT}
            -DWORKDIR=${CMAKE_CURRENT_BINARY_DIR}
            -P ${CMAKE_SOURCE_DIR}/tests/cmake/list_gtest_groups.cmake
        BYPRODUCTS ${groups}
        VERBATIM)
    # CTest reads the groups when it runs; before the first link there are none, and a test
    # that says so fails instead of the executable's tests silently missing.
    set(include ${CMAKE_CURRENT_BINARY_DIR}/${name}_include.cmake)
    file(WRITE ${include}
        "if(EXISTS [==[${groups}]==])\n"
        "  include([==[${groups}]==])\n"
        "else()\n"
        "  add_test([==[${name}_NOT_BUILT]==] [==[${name}_NOT_BUILT]==])\n"
        "endif()\n")
    set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES ${include})
endfunction()

vkmorph_test(core_tests
    SOURCES core/morph_test.cpp core/cpu_morph_test.cpp core/mesh_test.cpp core/timing_test.cpp core/camera_test.cpp
        core/easing_test.cpp core/animation_test.cpp core/curve_test.cpp
        core/transform_track_test.cpp core/scene_test.cpp core/asset_test.cpp
        core/bench_mesh_test.cpp core/delta_format_test.cpp core/messages_test.cpp core/morph_framing_test.cpp
        core/skin_test.cpp
        core/tone_map_test.cpp
    LIBS morph_core LABELS core)

vkmorph_test(io_tests
    SOURCES io/obj_loader_test.cpp io/obj_writer_test.cpp io/image_io_test.cpp io/animation_output_test.cpp io/scene_loader_test.cpp
        io/gltf_loader_test.cpp io/gltf_resources_test.cpp io/gltf_accessors_test.cpp
        io/gltf_meshes_test.cpp io/gltf_nodes_test.cpp io/gltf_animation_test.cpp
        io/gltf_materials_test.cpp io/texture_image_test.cpp io/obj_materials_test.cpp
        io/gltf_samples_test.cpp io/gltf_assets_weights_test.cpp io/gltf_assets_geometry_test.cpp io/gltf_validation_test.cpp io/plot_test.cpp
        io/gltf_quantized_test.cpp io/writer_decode_test.cpp io/gltf_skins_test.cpp
    LIBS morph_io GIF::GIF ZLIB::ZLIB LABELS io)
# tools/gltf_writer.h: the glTF writer io/gltf_builder.h shares with the asset generator.
target_include_directories(io_tests PRIVATE ${CMAKE_SOURCE_DIR})

# The source tree's own rules (tools/check_layout.sh): CLI11 only under src/cli, no src file over
# 700 lines, no option name in a message below the app. Reads the tree, runs anywhere.
add_test(NAME layout.sourceRules
    COMMAND bash ${CMAKE_SOURCE_DIR}/tools/check_layout.sh ${CMAKE_SOURCE_DIR})
set_tests_properties(layout.sourceRules PROPERTIES LABELS core TIMEOUT 30)

add_subdirectory(gpu)
add_subdirectory(cli)
add_subdirectory(corpus)
add_subdirectory(valgrind)

# Every tests/mutations/*.patch has its header, changes the files it names, applies to the tree
# exactly as tools/mutate.sh applies it (no fuzz), and names tests that exist in this build: a
# patch whose code moved fails here, in the suite, rather than in the next mutation run.
add_test(NAME mutations.patchesApply
    COMMAND ${VKMORPH_BASH} ${CMAKE_SOURCE_DIR}/tools/mutate.sh --check ${CMAKE_BINARY_DIR})
set_tests_properties(mutations.patchesApply PROPERTIES LABELS mutations TIMEOUT 60)

# The pattern that turns a group whose every test was skipped into a CTest skip must not match a
# group whose tests failed (a skip outranks the exit status).
add_test(NAME groups.skipPatternMatchesOnlyAllSkipped
    COMMAND ${CMAKE_COMMAND} -P ${CMAKE_SOURCE_DIR}/tests/cmake/check_gtest_skip_pattern.cmake)
set_tests_properties(groups.skipPatternMatchesOnlyAllSkipped PROPERTIES LABELS core TIMEOUT 30)
