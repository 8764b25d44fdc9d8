# Writes OUTPUT: a C++ source defining FUNCTION() returning the text of INPUT.
file(READ "${INPUT}" CONTENT)
file(WRITE "${OUTPUT}.tmp"
  "// Generated from ${INPUT} by cmake/embed_file.cmake; do not edit.\n"
  "#include <string_view>\n"
  "namespace cornering {\n"
  "std::string_view ${FUNCTION}() {\n"
  "  static constexpr char text[] = R\"corn_toml(${CONTENT})corn_toml\";\n"
  "  return {text, sizeof(text) - 1};\n"
  "}\n"
  "}  // namespace cornering\n")
file(COPY_FILE "${OUTPUT}.tmp" "${OUTPUT}" ONLY_IF_DIFFERENT)
file(REMOVE "${OUTPUT}.tmp")
