# gnnav_embed_file(OUT_CPP SYMBOL INPUT): turns a data file into a C++ source that defines
#   std::string_view SYMBOL();   // the file's bytes
# so that programs carry their default data (the household sample) without a path to find. A
# user declares the function, at global scope, and calls it.
function(gnnav_embed_file out_cpp symbol input)
  add_custom_command(
    OUTPUT ${out_cpp}
    COMMAND ${CMAKE_COMMAND} -DINPUT=${input} -DOUTPUT=${out_cpp} -DSYMBOL=${symbol}
            -P ${PROJECT_SOURCE_DIR}/cmake/GnnavEmbedFileScript.cmake
    DEPENDS ${input} ${PROJECT_SOURCE_DIR}/cmake/GnnavEmbedFileScript.cmake
    COMMENT "Embedding ${input}")
endfunction()
