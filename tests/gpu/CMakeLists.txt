vkmorph_test(gpu_tests
    SOURCES morph_paths_test.cpp golden_test.cpp gltf_gpu_test.cpp soak_test.cpp
        determinism_test.cpp
    LIBS morph_render morph_io LABELS gpu)


# Every shader the build embeds must pass spirv-val, the Khronos SPIR-V validator.
find_program(SPIRV_VAL spirv-val)
if(SPIRV_VAL)
    foreach(spv ${VKMORPH_SHADER_SPVS})
        get_filename_component(name ${spv} NAME)
        add_test(NAME spirv_val.${name} COMMAND ${SPIRV_VAL} --target-env vulkan1.1 ${spv})
        set_tests_properties(spirv_val.${name} PROPERTIES LABELS shaders)
    endforeach()
endif()
