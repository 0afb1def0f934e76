# gnnav_embed_file(OUT_CPP SYMBOL INPUT): turns a data file into a C++ source that defines
#   extern const unsigned char SYMBOL[]; extern const std::size_t SYMBOL_size;
# so that programs carry their default data (the household sample) without a path to find.
function(gnnav_embed_file out_cpp symbol input)
  add_custom_command(
    OUTPUT ${out_cpp}
    COMMAND ${CMAKE_COMMAND} -DINPUT=${input} -DOUTPUT=${out_cpp} -DSYMBOL=${symbol}
            -P ${PROJECT_SOURCE_DIR}/cmake/GnnavEmbedFileScript.cmake
    DEPENDS ${input} ${PROJECT_SOURCE_DIR}/cmake/GnnavEmbedFileScript.cmake
    COMMENT "Embedding ${input}")
endfunction()
