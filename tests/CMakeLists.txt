find_package(GTest REQUIRED)

# Sanitizer builds (tools/sanitized_build.sh set the flags): the corpus bounds memory with ASan's
# limits instead of `ulimit -v`, the leak canary is built, and the valgrind test is left out.
set(VKMORPH_SANITIZED OFF)
set(VKMORPH_ADDRESS_SANITIZED OFF)
if(CMAKE_CXX_FLAGS MATCHES "-fsanitize=")
    set(VKMORPH_SANITIZED ON)
endif()
if(CMAKE_CXX_FLAGS MATCHES "-fsanitize=[a-z,-]*address")
    set(VKMORPH_ADDRESS_SANITIZED ON)
endif()
include(GoogleTest)

function(vkmorph_test name)
    cmake_parse_arguments(T "" "" "SOURCES;LIBS;LABELS" ${ARGN})
    add_executable(${name} ${T_SOURCES})
    target_compile_options(${name} PRIVATE ${VKMORPH_WARNINGS})
    target_include_directories(${name} PRIVATE ${CMAKE_SOURCE_DIR}/tests)
    target_compile_definitions(${name} PRIVATE
        VKMORPH_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
        VKMORPH_BINARY_DIR="${CMAKE_BINARY_DIR}")
    target_link_libraries(${name} PRIVATE ${T_LIBS} GTest::gtest GTest::gtest_main)
    gtest_discover_tests(${name} PROPERTIES LABELS "${T_LABELS}" DISCOVERY_TIMEOUT 60)
endfunction()

vkmorph_test(core_tests
    SOURCES core/morph_test.cpp core/cpu_morph_test.cpp core/mesh_test.cpp core/timing_test.cpp core/camera_test.cpp
        core/easing_test.cpp core/animation_test.cpp core/curve_test.cpp
        core/transform_track_test.cpp core/scene_test.cpp core/asset_test.cpp
        core/bench_mesh_test.cpp core/delta_format_test.cpp core/messages_test.cpp
        core/tone_map_test.cpp
    LIBS morph_core LABELS core)

vkmorph_test(io_tests
    SOURCES io/obj_loader_test.cpp io/obj_writer_test.cpp io/image_io_test.cpp io/animation_output_test.cpp io/scene_loader_test.cpp
        io/gltf_loader_test.cpp io/gltf_resources_test.cpp io/gltf_accessors_test.cpp
        io/gltf_meshes_test.cpp io/gltf_nodes_test.cpp io/gltf_animation_test.cpp
        io/gltf_materials_test.cpp io/texture_image_test.cpp io/obj_materials_test.cpp
        io/gltf_samples_test.cpp io/gltf_assets_weights_test.cpp io/gltf_assets_geometry_test.cpp io/gltf_validation_test.cpp io/plot_test.cpp
        io/gltf_quantized_test.cpp
    LIBS morph_io GIF::GIF LABELS io)
# tools/gltf_writer.h: the glTF writer io/gltf_builder.h shares with the asset generator.
target_include_directories(io_tests PRIVATE ${CMAKE_SOURCE_DIR})

add_subdirectory(gpu)
add_subdirectory(cli)
add_subdirectory(corpus)
add_subdirectory(valgrind)
