vkmorph_test(gpu_tests
    SOURCES morph_paths_test.cpp golden_test.cpp gltf_gpu_test.cpp soak_test.cpp
        determinism_test.cpp validation_teardown_test.cpp planted_bug_test.cpp
        delta_storage_test.cpp extra_attributes_test.cpp shading_test.cpp material_render_test.cpp
        store_limits_test.cpp
        skin_paths_test.cpp
        tone_map_render_test.cpp
    LIBS morph_render morph_io LABELS gpu)
# tools/gltf_writer.h, through io/gltf_builder.h: the quantized glTF files of delta_storage_test.
target_include_directories(gpu_tests PRIVATE ${CMAKE_SOURCE_DIR})

# In AddressSanitizer builds only: passes when LeakSanitizer reports the canary's own leak, with
# a stack that names the function that leaked it.
if(VKMORPH_ADDRESS_SANITIZED)
    add_executable(leak_canary leak_canary.cpp)
    target_compile_options(leak_canary PRIVATE ${VKMORPH_WARNINGS})
    target_include_directories(leak_canary PRIVATE ${CMAKE_SOURCE_DIR}/tests)
    target_link_libraries(leak_canary PRIVATE morph_vk GTest::gtest)
    add_test(NAME sanitizer.leakCanaryIsReported COMMAND leak_canary)
    set_tests_properties(sanitizer.leakCanaryIsReported PROPERTIES LABELS "gpu;sanitizer"
        PASS_REGULAR_EXPRESSION "Direct leak of 123 byte\\(s\\) in 1 object\\(s\\)[^=]*leakOneBlockOnPurpose"
        SKIP_RETURN_CODE 77)
endif()

# Every shader the build embeds passes spirv-val, the Khronos SPIR-V validator: the build checks
# each binary before embedding it, and these tests check the same files again, so a report names
# them.
foreach(spv ${VKMORPH_SHADER_SPVS})
    get_filename_component(name ${spv} NAME)
    add_test(NAME spirv_val.${name} COMMAND ${SPIRV_VAL} --target-env vulkan1.1 ${spv})
    set_tests_properties(spirv_val.${name} PROPERTIES LABELS shaders)
endforeach()

# Its own executable: it replaces the global operator new to count allocations, which cannot be
# done beside ASan's. An ASan build runs the unsanitized build's executable instead
# (VKMORPH_PLAIN_BUILD, tests/CMakeLists.txt), as one test.
if(VKMORPH_ADDRESS_SANITIZED AND VKMORPH_PLAIN_BUILD)
    include(${CMAKE_SOURCE_DIR}/tests/cmake/gtest_skip_pattern.cmake)
    set(plain_allocation_tests ${VKMORPH_PLAIN_BUILD}/tests/gpu/gpu_allocation_tests)
    add_test(NAME FrameAllocationTest.unsanitized COMMAND ${plain_allocation_tests})
    set_tests_properties(FrameAllocationTest.unsanitized PROPERTIES LABELS gpu TIMEOUT 600
        SKIP_REGULAR_EXPRESSION "${VKMORPH_GTEST_ALL_SKIPPED}")
else()
    vkmorph_test(gpu_allocation_tests
        SOURCES frame_allocation_test.cpp
        LIBS morph_app LABELS gpu)
    # tools/morph_sheet_gltf.h: the glTF files the render command is run on.
    target_include_directories(gpu_allocation_tests PRIVATE ${CMAKE_SOURCE_DIR})
endif()
