# Script mode helper for gnnav_embed_file: writes OUTPUT with the bytes of INPUT as an array and
# a function SYMBOL() that returns them as text (one NUL follows, not counted). The array is
# named after SYMBOL too: in a unity build several of these files share a unit.
file(READ "${INPUT}" hex HEX)
string(LENGTH "${hex}" hex_len)
math(EXPR size "${hex_len} / 2")
string(REGEX REPLACE "([0-9a-f][0-9a-f])" "0x\\1," body "${hex}")
string(REGEX REPLACE "(0x..,0x..,0x..,0x..,0x..,0x..,0x..,0x..,0x..,0x..,0x..,0x..,0x..,0x..,0x..,0x..,)" "\\1\n" body "${body}")
file(WRITE "${OUTPUT}.tmp"
"// Generated from ${INPUT} by cmake/GnnavEmbedFileScript.cmake; do not edit.\n#include <string_view>\n"
"namespace {\nalignas(64) const unsigned char ${SYMBOL}_bytes[] = {\n${body}0x00};\n}  // namespace\n"
"std::string_view ${SYMBOL}();\n"
"std::string_view ${SYMBOL}() { return {reinterpret_cast<const char*>(${SYMBOL}_bytes), ${size}}; }\n")
file(RENAME "${OUTPUT}.tmp" "${OUTPUT}")
