# The public library (README.md, "Using geardyn as a library"): the headers
# stand alone, libgeardyn.so exports exactly their GD_API functions, and an
# installed tree builds and runs examples/embed.c through pkg-config and
# through find_package(geardyn).
add_test(NAME public_headers
  COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/check_public_headers.sh ${CMAKE_C_COMPILER}
          ${PROJECT_SOURCE_DIR}/include ${PROJECT_BINARY_DIR}/generated)
add_test(NAME libgeardyn_exports
  COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/check_exports.sh $<TARGET_FILE:geardyn_shared>
          ${PROJECT_SOURCE_DIR}/include ${PROJECT_BINARY_DIR}/generated)
# A program linked against a sanitizer build of the library needs the
# sanitizer's runtime too (ASan must come first in the library list).
add_test(NAME library_install
  COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/check_install.sh ${CMAKE_COMMAND}
          ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR} ${CMAKE_C_COMPILER}
          "${GD_SANITIZE_FLAGS_STRING}")
