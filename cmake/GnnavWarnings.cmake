# gnnav_set_warnings(target): the project's warning policy, applied to every target we own.
# Third-party headers are included as SYSTEM so their warnings do not drown ours.
function(gnnav_set_warnings target)
  target_compile_options(${target} PRIVATE
    $<$<COMPILE_LANGUAGE:CXX>:-Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor
                              -Wcast-align -Woverloaded-virtual
>
    # GCC 12 reports false -Wrestrict hits inside std::string's operator+ (GCC bug 105651); they
    # are not in our code. With -march=native it reports "__Y may be used uninitialized" inside
    # its own AVX-512 intrinsics when Eigen inlines them (GCC bug 105593), also not our code.
    # Clang (the sanitizer and fuzz tree) has neither warning.
    $<$<AND:$<COMPILE_LANGUAGE:CXX>,$<CXX_COMPILER_ID:GNU>>:-Wno-restrict -Wno-maybe-uninitialized>)
  if(GNNAV_WERROR)
    target_compile_options(${target} PRIVATE -Werror)
  endif()
endfunction()
