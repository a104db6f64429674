# Embeds every data_schema/*.yaml into the io library so readers check files against the
# very schema text that documents them; data_schema/ stays the single source of truth.
file(GLOB GRAINTRACE_SCHEMA_FILES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/data_schema/*.yaml)
set(GRAINTRACE_SCHEMAS_CPP ${CMAKE_BINARY_DIR}/generated/schemas.cpp)
add_custom_command(OUTPUT ${GRAINTRACE_SCHEMAS_CPP}
  COMMAND ${CMAKE_COMMAND} -DOUTPUT=${GRAINTRACE_SCHEMAS_CPP} -DSCHEMA_DIR=${CMAKE_SOURCE_DIR}/data_schema
          -P ${CMAKE_SOURCE_DIR}/cmake/write_schemas.cmake
  DEPENDS ${GRAINTRACE_SCHEMA_FILES} ${CMAKE_SOURCE_DIR}/cmake/write_schemas.cmake
  COMMENT "Embedding data_schema/*.yaml")
