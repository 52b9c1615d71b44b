# tests/hygiene.cmake — checks on the sources themselves rather than on a
# module: no comment, test or README line cites the design folder beside
# the repository or an issue number (tests/check_comments.sh).
add_test(NAME check_comments
         COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/check_comments.sh ${PROJECT_SOURCE_DIR})
