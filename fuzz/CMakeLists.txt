# libFuzzer harnesses, built only with -DVKMORPH_FUZZ=ON and clang (see tools/fuzz.sh). The
# libraries they link are compiled with -fsanitize=fuzzer-no-link (below) on top of the
# build's -fsanitize=address,undefined (tools/sanitized_build.sh).
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "VKMORPH_FUZZ needs clang (libFuzzer); configure with CXX=clang++")
endif()

foreach(harness fuzz_obj fuzz_scene fuzz_gltf)
    add_executable(${harness} ${harness}.cpp)
    target_compile_options(${harness} PRIVATE ${VKMORPH_WARNINGS}
        -fsanitize=fuzzer,address,undefined)
    target_link_options(${harness} PRIVATE -fsanitize=fuzzer,address,undefined)
    target_link_libraries(${harness} PRIVATE morph_io)
endforeach()

# libFuzzer's coverage instrumentation where the harnesses search: the loaders (morph_io) and
# what they call (morph_core). The rest of the sanitized build (Vulkan, renderer, app, tests)
# goes without it, which keeps that build and its tests faster.
foreach(library morph_core morph_io)
    target_compile_options(${library} PRIVATE -fsanitize=fuzzer-no-link)
endforeach()
