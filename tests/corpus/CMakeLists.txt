# The bad-input corpus: one ctest per line of cases.txt, each running run_case.sh on the real
# binary. cases.txt is read at configure time; CONFIGURE_DEPENDS re-runs configure when it
# changes, so a new case needs no CMake edit.
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS
    ${CMAKE_CURRENT_SOURCE_DIR}/cases.txt)
file(STRINGS ${CMAKE_CURRENT_SOURCE_DIR}/cases.txt vkmorph_corpus_lines ENCODING UTF-8)

find_program(VKMORPH_BASH bash REQUIRED)
# How run_case.sh bounds memory: `ulimit -v` normally; in an AddressSanitizer build (whose shadow
# memory needs terabytes of address space) ASan's own limits on resident memory and on any
# single allocation instead.
if(VKMORPH_ADDRESS_SANITIZED)
    set(vkmorph_corpus_memory asan)
else()
    set(vkmorph_corpus_memory ulimit)
endif()
set(vkmorph_corpus_names "")
foreach(line IN LISTS vkmorph_corpus_lines)
    if(line MATCHES "^[ \t]*(#|$)")
        continue()
    endif()
    # name|args|substring. The substring may be anything but '|'; it cannot hold ';' either,
    # since CMake lists use it.
    if(NOT line MATCHES "^([A-Za-z0-9_.-]+)\\|([^|]+)\\|([^|]+)$")
        message(FATAL_ERROR "tests/corpus/cases.txt: malformed line: ${line}")
    endif()
    set(name ${CMAKE_MATCH_1})
    set(args ${CMAKE_MATCH_2})
    set(substring ${CMAKE_MATCH_3})
    if(name IN_LIST vkmorph_corpus_names)
        message(FATAL_ERROR "tests/corpus/cases.txt: duplicate case name ${name}")
    endif()
    list(APPEND vkmorph_corpus_names ${name})
    add_test(NAME corpus.${name}
        COMMAND ${VKMORPH_BASH} ${CMAKE_CURRENT_SOURCE_DIR}/run_case.sh
            $<TARGET_FILE:vkmorph> ${name} "${args}" "${substring}"
            ${CMAKE_CURRENT_BINARY_DIR}/out/${name} ${vkmorph_corpus_memory})
    set_tests_properties(corpus.${name} PROPERTIES LABELS corpus TIMEOUT 30)
endforeach()
list(LENGTH vkmorph_corpus_names vkmorph_corpus_count)
if(vkmorph_corpus_count LESS 60)
    message(FATAL_ERROR "tests/corpus/cases.txt: only ${vkmorph_corpus_count} cases")
endif()

# The committed corpus is what tools/make_corpus.cpp writes, byte for byte.
add_test(NAME corpus.generatorReproducesCommittedFiles
    COMMAND ${VKMORPH_BASH} ${CMAKE_CURRENT_SOURCE_DIR}/check_generator.sh
        $<TARGET_FILE:vkmorph_make_corpus> ${CMAKE_CURRENT_BINARY_DIR}/generated)
set_tests_properties(corpus.generatorReproducesCommittedFiles PROPERTIES LABELS corpus TIMEOUT 60)
