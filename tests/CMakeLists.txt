pkg_check_modules(CMOCKA REQUIRED IMPORTED_TARGET cmocka)

# Every tests/test_<module>.c is one cmocka executable and one ctest test.
file(GLOB FB_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.c)
foreach(src ${FB_TEST_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE freeboard_static PkgConfig::CMOCKA PkgConfig::FB_YAML m)
  target_include_directories(${name} PRIVATE ${FB_PRIVATE_INCLUDE_DIRS})
  target_compile_definitions(${name} PRIVATE
    FB_TEST_DATA_DIR="${PROJECT_SOURCE_DIR}/tests/data"
    FB_DATA_DIR="${PROJECT_SOURCE_DIR}/data"
    FB_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  add_test(NAME ${name} COMMAND ${name})
endforeach()

# Command-line tests: shell scripts tests/cli_*.sh run against the built program.
if(FB_BUILD_APPS)
  file(GLOB FB_CLI_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cli_*.sh)
  foreach(script ${FB_CLI_TESTS})
    get_filename_component(name ${script} NAME_WE)
    add_test(NAME ${name} COMMAND sh ${script} $<TARGET_FILE:freeboard_cli> ${PROJECT_SOURCE_DIR})
  endforeach()
  # A sanitizer build's library cannot be loaded into the uninstrumented python: the docs'
  # python blocks run in the plain build (as the python test does).
  if(FB_SANITIZE)
    set_tests_properties(cli_docs PROPERTIES ENVIRONMENT "FB_SANITIZED=1")
  endif()
endif()

# The Python package (python/): pytest under Debian's interpreter, against the built library and
# program (not in a sanitizer build: its library cannot be loaded into an uninstrumented python).
if(FB_BUILD_APPS AND NOT FB_SANITIZE)
  add_test(NAME python COMMAND /usr/bin/python3 -m pytest -q -p no:cacheprovider
    ${PROJECT_SOURCE_DIR}/python/tests)
  set_tests_properties(python PROPERTIES ENVIRONMENT
    "PYTHONPATH=${PROJECT_SOURCE_DIR}/python;PYTHONDONTWRITEBYTECODE=1;FREEBOARD_LIBRARY=$<TARGET_FILE:freeboard>;FREEBOARD_CLI=$<TARGET_FILE:freeboard_cli>")
endif()

# The key table of docs/cli.md is generated from the case schema (tests/tools/keys_table.c):
# keys_doc fails when the doc's block is not what the tool prints.
add_executable(keys_table tools/keys_table.c)
target_link_libraries(keys_table PRIVATE freeboard_static PkgConfig::FB_YAML m)
target_include_directories(keys_table PRIVATE ${FB_PRIVATE_INCLUDE_DIRS})
add_test(NAME keys_doc COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/keys_doc.sh
  $<TARGET_FILE:keys_table> ${PROJECT_SOURCE_DIR}/docs/cli.md)

# The library's layers: every include of src/ and include/ within its layer or below
# (tests/tools/check_layers.py), and the check itself fails on a violation.
add_test(NAME layers COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/layers.sh ${PROJECT_SOURCE_DIR})

# docs/architecture.md: no table cell over 300 characters (tests/tools/check_doc_tables.py), and
# the check itself fails on a cell of 301.
add_test(NAME architecture_doc COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/architecture_doc.sh ${PROJECT_SOURCE_DIR})
