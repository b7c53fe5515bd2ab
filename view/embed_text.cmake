# Writes OUTPUT, a C++ file defining isopart::page_assets::SYMBOL as the text of INPUT
# (raw string literals in chunks, the delimiter checked absent from the text).
file(READ "${INPUT}" text)
string(FIND "${text}" ")isopart_asset\"" clash)
if(NOT clash EQUAL -1)
  message(FATAL_ERROR "${INPUT} contains the raw string delimiter")
endif()
string(LENGTH "${text}" length)
file(WRITE "${OUTPUT}" "// Generated from ${INPUT} by embed_text.cmake.\n#include <string_view>\n"
  "namespace isopart::page_assets {\nextern const std::string_view ${SYMBOL};\n"
  "const std::string_view ${SYMBOL} =\n")
set(offset 0)
while(offset LESS length)
  string(SUBSTRING "${text}" ${offset} 30000 chunk)
  file(APPEND "${OUTPUT}" "R\"isopart_asset(${chunk})isopart_asset\"\n")
  math(EXPR offset "${offset} + 30000")
endwhile()
file(APPEND "${OUTPUT}" ";\n}  // namespace isopart::page_assets\n")
