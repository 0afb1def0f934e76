#pragma once
// UTF-8 validation (RFC 3629: no overlong forms, no surrogates, nothing above U+10FFFF), for
// text handed to parsers that trust it. TinyXML, under urdfdom, steps over a multibyte
// character by the length its lead byte announces: a lead byte cut off at the end of the text
// made it step past the terminating NUL and read beyond the buffer (the URDF fuzzer found it).
#include <cstddef>
#include <string_view>

namespace gnnav {

// The offset of the first byte that does not start or continue a valid sequence, or npos.
std::size_t first_invalid_utf8(std::string_view text);

}  // namespace gnnav
