cmake_minimum_required(VERSION 3.22)
project(vkmorph VERSION 0.1.0 LANGUAGES CXX)

# Layers, arrows pointing down only (see docs in README.md); no two libraries need each other:
#   morph_cli (vkmorph executable) -> morph_view, morph_bench -> morph_app
#   morph_app -> morph_render -> morph_vk -> Vulkan
#             -> morph_io -> morph_core (GLM only)
# so core and io tests build and pass on a machine without Vulkan.

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
    set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()

option(VKMORPH_BUILD_TESTS "Build the GoogleTest suite" ON)
option(VKMORPH_WERROR "Treat compiler warnings as errors" OFF)
option(VKMORPH_FUZZ "Build the libFuzzer harnesses in fuzz/ (clang; see tools/fuzz.sh)" OFF)

# -Wno-missing-field-initializers: the Vulkan idiom `VkFooCreateInfo info{VK_STRUCTURE_TYPE_...}`
# sets sType and value-initializes the rest on purpose.
set(VKMORPH_WARNINGS -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion
    -Wno-missing-field-initializers)
if(VKMORPH_WERROR)
    list(APPEND VKMORPH_WARNINGS -Werror)
endif()

find_package(glm REQUIRED)
find_package(Vulkan REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(Threads REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(STB REQUIRED IMPORTED_TARGET stb)
find_package(ZLIB REQUIRED)
find_package(GIF REQUIRED)
find_program(GLSLANG_VALIDATOR glslangValidator REQUIRED)

# ---------------------------------------------------------------------------------------------
# Shaders: each is compiled once to SPIR-V at build time, that binary is checked by spirv-val
# (the Khronos SPIR-V validator; the build fails on an invalid module), and the same binary is
# embedded as a uint32_t array (cmake/embed_spirv.cmake), so the program never looks up shader
# files at run time and what was validated is what runs.
set(VKMORPH_GENERATED_DIR ${CMAKE_BINARY_DIR}/generated)
file(MAKE_DIRECTORY ${VKMORPH_GENERATED_DIR}/shaders)
file(GLOB VKMORPH_SHADER_INCLUDES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/shaders/shared/*)
find_program(SPIRV_VAL spirv-val REQUIRED)
# Each entry: symbol, source, extra glslang flags (';'-free). morph_vert both draws and, by a
# specialization constant, captures (so the tested binary is the drawn one);
# morph_vert_no_stores is the same code without the capture store, for devices that lack
# vertexPipelineStoresAndAtomics; morph_vert_streamsN read the first N position deltas as vertex
# attributes (see morph.vert). The *_shading vertex shaders add the outputs of the shading views
# (shading.frag, shared/shading_attributes.glsl) and draw only (no stores, no delta streams).
set(VKMORPH_SHADERS
    "morph_vert|morph.vert|"
    "morph_vert_no_stores|morph.vert|-DMORPH_NO_VERTEX_STORES"
    "morph_vert_streams1|morph.vert|-DMORPH_DELTA_STREAMS=1"
    "morph_vert_streams2|morph.vert|-DMORPH_DELTA_STREAMS=2"
    "morph_vert_streams4|morph.vert|-DMORPH_DELTA_STREAMS=4"
    "morph_vert_streams8|morph.vert|-DMORPH_DELTA_STREAMS=8"
    "mesh_vert|mesh.vert|"
    "mesh_frag|mesh.frag|"
    "morph_vert_shading|morph.vert|-DMORPH_SHADING_VIEWS -DMORPH_NO_VERTEX_STORES"
    "mesh_vert_shading|mesh.vert|-DMORPH_SHADING_VIEWS"
    "shading_frag|shading.frag|"
    "morph_comp|morph.comp|"
    "device_copy_comp|device_copy.comp|")
set(VKMORPH_SHADER_HEADERS)
set(VKMORPH_SHADER_SPVS)
if(CMAKE_BUILD_TYPE STREQUAL "Release")
    set(VKMORPH_SHADER_DEBUG "")
else()
    set(VKMORPH_SHADER_DEBUG "-g")
endif()
foreach(entry ${VKMORPH_SHADERS})
    string(REPLACE "|" ";" parts "${entry}")
    list(GET parts 0 symbol)
    list(GET parts 1 source)
    list(LENGTH parts partCount)
    set(defines "")
    if(partCount GREATER 2)
        list(GET parts 2 defines)
        separate_arguments(defines UNIX_COMMAND "${defines}")
    endif()
    set(header ${VKMORPH_GENERATED_DIR}/shaders/${symbol}.h)
    set(spv ${VKMORPH_GENERATED_DIR}/shaders/${symbol}.spv)
    add_custom_command(
        OUTPUT ${spv}
        COMMAND ${GLSLANG_VALIDATOR} -V --target-env vulkan1.1 ${VKMORPH_SHADER_DEBUG} ${defines}
                -I${CMAKE_SOURCE_DIR}/shaders/shared -o ${spv} ${CMAKE_SOURCE_DIR}/shaders/${source}
        COMMAND ${SPIRV_VAL} --target-env vulkan1.1 ${spv}
        DEPENDS ${CMAKE_SOURCE_DIR}/shaders/${source} ${VKMORPH_SHADER_INCLUDES}
        COMMENT "Compiling and validating shader ${symbol}"
        VERBATIM)
    add_custom_command(
        OUTPUT ${header}
        COMMAND ${CMAKE_COMMAND} -DSPV=${spv} -DHEADER=${header} -DSYMBOL=${symbol}_spv
                -P ${CMAKE_SOURCE_DIR}/cmake/embed_spirv.cmake
        DEPENDS ${spv} ${CMAKE_SOURCE_DIR}/cmake/embed_spirv.cmake
        COMMENT "Embedding shader ${symbol}"
        VERBATIM)
    list(APPEND VKMORPH_SHADER_HEADERS ${header})
    list(APPEND VKMORPH_SHADER_SPVS ${spv})
endforeach()
add_custom_target(vkmorph_shaders DEPENDS ${VKMORPH_SHADER_HEADERS})

# ---------------------------------------------------------------------------------------------
function(vkmorph_library name)
    add_library(${name} STATIC ${ARGN})
    target_include_directories(${name} PUBLIC ${CMAKE_SOURCE_DIR}/src)
    target_compile_options(${name} PRIVATE ${VKMORPH_WARNINGS})
endfunction()

vkmorph_library(morph_core
    src/core/mesh.cpp
    src/core/material.cpp
    src/core/morph.cpp
    src/core/cpu_morph.cpp
    src/core/delta_format.cpp
    src/core/bench_mesh.cpp
    src/core/timing.cpp
    src/core/messages.cpp
    src/core/camera.cpp
    src/core/convex_polygon.cpp
    src/core/morph_framing.cpp
    src/core/image.cpp
    src/core/easing.cpp
    src/core/curve.cpp
    src/core/animation.cpp
    src/core/transform_track.cpp
    src/core/scene.cpp
    src/core/asset.cpp
    src/core/skin.cpp
    src/core/tone_map.cpp)
find_package(Threads REQUIRED)
target_link_libraries(morph_core PUBLIC glm::glm PRIVATE Threads::Threads)
# CpuMorph must equal the reference bit for bit, so both must round every w * d before adding it:
# GCC's default -ffp-contract=fast would fuse them into FMAs on any -march that has FMA.
# The skinning reference (skin.cpp) is unfused too, as skin.glsl's `precise` keeps the shaders.
# -fno-math-errno lets GCC vectorize sqrtf in CpuMorph's renormalization; it changes no value
# (only whether sqrt of a negative sets errno, and a sum of squares is never negative).
set_source_files_properties(src/core/morph.cpp src/core/cpu_morph.cpp src/core/skin.cpp
    PROPERTIES COMPILE_OPTIONS "$<$<CXX_COMPILER_ID:GNU,Clang>:-ffp-contract=off>")
set_property(SOURCE src/core/cpu_morph.cpp APPEND PROPERTY COMPILE_OPTIONS
    "$<$<CXX_COMPILER_ID:GNU,Clang>:-fno-math-errno>")

vkmorph_library(morph_io
    src/io/obj_loader.cpp
    src/io/obj_writer.cpp
    src/io/image_io.cpp
    src/io/gif_writer.cpp
    src/io/png_write_queue.cpp
    src/io/y4m_writer.cpp
    src/io/bitmap_font.cpp
    src/io/atomic_file.cpp
    src/io/file_read.cpp
    src/io/messages.cpp
    src/io/input_limits.cpp
    src/io/json_document.cpp
    src/io/scene_loader.cpp
    src/io/scene_keyframes.cpp
    src/io/scene_weights.cpp
    src/io/plot.cpp
    src/io/json_depth.cpp
    src/io/glb_container.cpp
    src/io/gltf_schema.cpp
    src/io/gltf_loader.cpp
    src/io/texture_image.cpp
    src/io/confined_path.cpp
    src/io/mtl_loader.cpp
    src/io/obj_materials.cpp
    src/io/gltf/resources.cpp
    src/io/gltf/materials.cpp
    src/io/gltf/accessors.cpp
    src/io/gltf/sparse.cpp
    src/io/gltf/meshes.cpp
    src/io/gltf/targets.cpp
    src/io/gltf/quantized_targets.cpp
    src/io/gltf/nodes.cpp
    src/io/gltf/skins.cpp
    src/io/gltf/animation.cpp
    src/io/tinygltf_impl.cpp)
target_link_libraries(morph_io PUBLIC morph_core PRIVATE PkgConfig::STB ZLIB::ZLIB GIF::GIF nlohmann_json::nlohmann_json Threads::Threads)

vkmorph_library(morph_vk
    src/vk/check.cpp
    src/vk/fault_injection.cpp
    src/vk/context.cpp
    src/vk/leak_check_support.cpp
    src/vk/buffer.cpp
    src/vk/image.cpp
    src/vk/pipeline.cpp
    src/vk/commands.cpp
    src/vk/timestamp_queries.cpp
    src/vk/swapchain.cpp
    src/vk/descriptor_writer.cpp)
target_link_libraries(morph_vk PUBLIC Vulkan::Vulkan)

vkmorph_library(morph_render
    src/render/material_resources.cpp
    src/render/morph_target_buffers.cpp
    src/render/morph_target_frame.cpp
    src/render/store_limits.cpp
    src/render/draw_options.cpp
    src/render/morph_renderer.cpp
    src/render/device_copy.cpp
    src/render/morph_renderer_pipelines.cpp
    src/render/morph_renderer_readback.cpp
    src/render/skin_buffers.cpp
    src/render/offscreen_target.cpp)
add_dependencies(morph_render vkmorph_shaders)
target_include_directories(morph_render PRIVATE ${VKMORPH_GENERATED_DIR}
    PUBLIC ${CMAKE_SOURCE_DIR}/shaders)
target_link_libraries(morph_render PUBLIC morph_vk morph_core)

vkmorph_library(morph_app
    src/app/exit_status.cpp
    src/app/file_names.cpp
    src/app/morph_source.cpp
    src/app/obj_source.cpp
    src/app/scene_source.cpp
    src/app/gltf_source.cpp
    src/app/command_support.cpp
    src/app/animation_output.cpp
    src/app/progress.cpp
    src/app/interrupt.cpp
    src/app/empty_frame.cpp
    src/app/render_command.cpp
    src/app/export_command.cpp
    src/app/plan_command.cpp
    src/app/info_command.cpp
    src/app/diff_command.cpp)
target_link_libraries(morph_app PUBLIC morph_render morph_io PRIVATE Threads::Threads)

# The bench: its sweeps, the STREAM measurement and its reports, over the app's input model and
# the renderer.
vkmorph_library(morph_bench
    src/bench/bench_command.cpp
    src/bench/bench_record.cpp
    src/bench/measure.cpp
    src/bench/generated_sweep.cpp
    src/bench/file_bench.cpp
    src/bench/json_report.cpp
    src/bench/table_report.cpp
    src/bench/plot_report.cpp
    src/bench/stream_bandwidth.cpp)
target_link_libraries(morph_bench PUBLIC morph_app PRIVATE nlohmann_json::nlohmann_json Threads::Threads)

# `view`: GLFW and Dear ImGui from Debian (libglfw3-dev, libimgui-dev). The package ships
# libimgui.a and the backends' headers; the GLFW and Vulkan backends themselves come as example
# sources, built here from where the package puts them.
find_package(glfw3 3.3 REQUIRED)
set(VKMORPH_IMGUI_BACKENDS "/usr/share/doc/libimgui-dev/examples/backends" CACHE PATH
    "Where libimgui-dev puts imgui_impl_glfw.cpp and imgui_impl_vulkan.cpp")
# Some minimal images tell dpkg to drop /usr/share/doc (a path-exclude in /etc/dpkg/dpkg.cfg.d),
# which removes these sources even though libimgui-dev is installed: say so instead of failing
# on a missing file.
foreach(backend imgui_impl_glfw.cpp imgui_impl_vulkan.cpp)
    if(NOT EXISTS "${VKMORPH_IMGUI_BACKENDS}/${backend}")
        message(FATAL_ERROR "${VKMORPH_IMGUI_BACKENDS}/${backend} is missing, although "
            "libimgui-dev should install it: if /etc/dpkg/dpkg.cfg.d excludes /usr/share/doc, "
            "allow /usr/share/doc/libimgui-dev/* and reinstall libimgui-dev, or set "
            "VKMORPH_IMGUI_BACKENDS to a folder holding the package's backends")
    endif()
endforeach()
find_path(VKMORPH_IMGUI_INCLUDE imgui.h PATH_SUFFIXES imgui REQUIRED)
find_library(VKMORPH_IMGUI_LIBRARY NAMES imgui REQUIRED)
add_library(morph_imgui_backends STATIC
    ${VKMORPH_IMGUI_BACKENDS}/imgui_impl_glfw.cpp
    ${VKMORPH_IMGUI_BACKENDS}/imgui_impl_vulkan.cpp)
target_include_directories(morph_imgui_backends SYSTEM PUBLIC
    ${VKMORPH_IMGUI_INCLUDE} ${VKMORPH_IMGUI_INCLUDE}/backends)
target_link_libraries(morph_imgui_backends PUBLIC ${VKMORPH_IMGUI_LIBRARY} glfw Vulkan::Vulkan)

# The window: `view` over the app's input model and command helpers, in a library of its own so
# that only it sees the ImGui and GLFW headers.
vkmorph_library(morph_view
    src/app/view/viewer.cpp
    src/app/view/viewer_panel.cpp
    src/app/view/presenter.cpp
    src/app/view/window.cpp
    src/app/view/orbit_camera.cpp
    src/app/view/view_script.cpp)
target_link_libraries(morph_view PUBLIC morph_app PRIVATE morph_imgui_backends)

# The command line, the only user of CLI11: every command's options, parsed into the plain
# structs that the app, view and bench run functions take.
vkmorph_library(morph_cli
    src/cli/command_line.cpp
    src/cli/input_options.cpp
    src/cli/command_options.cpp
    src/cli/bench_options.cpp
    src/cli/number_list.cpp)
target_link_libraries(morph_cli PUBLIC morph_app morph_view morph_bench PRIVATE CLI11::CLI11)

add_executable(vkmorph src/cli/main.cpp)
target_compile_options(vkmorph PRIVATE ${VKMORPH_WARNINGS})
target_link_libraries(vkmorph PRIVATE morph_cli)

# ---------------------------------------------------------------------------------------------
# Installing: `cmake --install build --prefix DIR` puts vkmorph in DIR/bin and its man page in
# DIR/share/man/man1. The program needs nothing from the source tree at run time (its shaders
# are embedded), so the installed copy runs from any folder. `cpack -G DEB` (in build/) packs
# the same files into a Debian package whose dependencies dpkg-shlibdeps reads off the binary.
include(GNUInstallDirs)
set(VKMORPH_MAN_PAGE ${CMAKE_BINARY_DIR}/vkmorph.1)
add_custom_command(OUTPUT ${VKMORPH_MAN_PAGE}
    COMMAND ${CMAKE_COMMAND} -DVKMORPH=$<TARGET_FILE:vkmorph> -DOUTPUT=${VKMORPH_MAN_PAGE}
        -DVERSION=${PROJECT_VERSION} -P ${CMAKE_SOURCE_DIR}/cmake/make_man_page.cmake
    DEPENDS vkmorph ${CMAKE_SOURCE_DIR}/cmake/make_man_page.cmake
    COMMENT "Writing the vkmorph(1) man page from the help texts")
add_custom_target(vkmorph_man_page ALL DEPENDS ${VKMORPH_MAN_PAGE})
# Installing copies what is built; it never builds (so a test may install the tree it runs in).
set(CMAKE_SKIP_INSTALL_ALL_DEPENDENCY ON)
install(TARGETS vkmorph RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(FILES ${VKMORPH_MAN_PAGE} DESTINATION ${CMAKE_INSTALL_MANDIR}/man1)
install(FILES README.md docs/USAGE.md DESTINATION ${CMAKE_INSTALL_DOCDIR})
set(CPACK_PACKAGE_NAME vkmorph)
set(CPACK_PACKAGE_VENDOR "vkmorph")
set(CPACK_PACKAGE_CONTACT "vkmorph maintainers <vkmorph@localhost>")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY
    "Blend-shape morphing renderer on Vulkan: renders, exports and benchmarks morph targets")
set(CPACK_DEBIAN_PACKAGE_SECTION graphics)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
# A Vulkan driver: lavapipe (in mesa-vulkan-drivers) runs it on any machine; a GPU's own driver
# does as well, so it is recommended, not required.
set(CPACK_DEBIAN_PACKAGE_RECOMMENDS "mesa-vulkan-drivers")
set(CPACK_STRIP_FILES ON)
set(CPACK_GENERATOR DEB)
include(CPack)

# The asset generators: their committed output lives in assets/ (see tools/make_assets.cpp and
# tools/make_gltf_assets.cpp).
add_executable(vkmorph_make_assets tools/make_assets.cpp)
target_compile_options(vkmorph_make_assets PRIVATE ${VKMORPH_WARNINGS})
target_link_libraries(vkmorph_make_assets PRIVATE morph_io)
add_executable(vkmorph_make_gltf_assets tools/make_gltf_assets.cpp)
target_compile_options(vkmorph_make_gltf_assets PRIVATE ${VKMORPH_WARNINGS})
target_link_libraries(vkmorph_make_gltf_assets PRIVATE morph_io nlohmann_json::nlohmann_json)
# tools/gltf_writer.h, shared with the io tests.
target_include_directories(vkmorph_make_gltf_assets PRIVATE ${CMAKE_SOURCE_DIR})
# The generated timing file of docs/PERFORMANCE.md (tools/morph_sheet_gltf.h), not committed.
add_executable(vkmorph_make_morph_sheet tools/make_morph_sheet.cpp)
target_compile_options(vkmorph_make_morph_sheet PRIVATE ${VKMORPH_WARNINGS})
target_link_libraries(vkmorph_make_morph_sheet PRIVATE morph_io)
target_include_directories(vkmorph_make_morph_sheet PRIVATE ${CMAKE_SOURCE_DIR})
# The bad-input corpus generator: its output is committed in tests/corpus/, and the ctest
# corpus.generatorReproducesCommittedFiles checks that it still writes exactly those files.
add_executable(vkmorph_make_corpus tools/make_corpus.cpp)
target_compile_options(vkmorph_make_corpus PRIVATE ${VKMORPH_WARNINGS})
target_link_libraries(vkmorph_make_corpus PRIVATE morph_io nlohmann_json::nlohmann_json)
target_include_directories(vkmorph_make_corpus PRIVATE ${CMAKE_SOURCE_DIR})

if(VKMORPH_BUILD_TESTS)
    enable_testing()
    add_subdirectory(tests)
endif()
if(VKMORPH_FUZZ)
    add_subdirectory(fuzz)
endif()
