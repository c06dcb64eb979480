# Writes the SPIR-V binary SPV as a C++ header HEADER that defines `const uint32_t SYMBOL[]`, so
# the binary that spirv-val checked is the one the program embeds, word for word.
# Usage: cmake -DSPV=in.spv -DHEADER=out.h -DSYMBOL=name -P embed_spirv.cmake
file(READ "${SPV}" bytes HEX)
string(LENGTH "${bytes}" hexLength)
math(EXPR remainder "${hexLength} % 8")
if(hexLength EQUAL 0 OR NOT remainder EQUAL 0)
    message(FATAL_ERROR "${SPV}: not a SPIR-V binary (its size is not a whole number of words)")
endif()
# SPIR-V words are stored little-endian: the word 0x07230203 (the magic) is the bytes 03 02 23 07.
string(REGEX REPLACE "(..)(..)(..)(..)" "0x\\4\\3\\2\\1," words "${bytes}")
string(REGEX REPLACE "(0x........,0x........,0x........,0x........,0x........,0x........,0x........,0x........,)"
       "\\1\n    " words "${words}")
file(WRITE "${HEADER}.tmp"
     "// Generated from ${SPV} by cmake/embed_spirv.cmake; do not edit.\n"
     "#pragma once\n#include <cstdint>\n"
     "inline constexpr uint32_t ${SYMBOL}[] = {\n    ${words}\n};\n")
file(RENAME "${HEADER}.tmp" "${HEADER}")
