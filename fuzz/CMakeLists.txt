# libFuzzer harnesses, built only with -DVKMORPH_FUZZ=ON and clang (see tools/fuzz.sh). The
# libraries they link must be compiled with -fsanitize=fuzzer-no-link,address,undefined, which
# tools/fuzz.sh sets in CMAKE_CXX_FLAGS for the whole fuzz build.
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
