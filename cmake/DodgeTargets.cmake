# Warnings for dodge's own targets (third-party headers stay quiet as SYSTEM includes).
function(dodge_set_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor)
  # GCC 12 at -O3 reports -Wrestrict inside libstdc++ for plain "a" + std::to_string(x) chains
  # (GCC bug 105329); the warning is about the library's inlined code, not ours.
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
    target_compile_options(${target} PRIVATE -Wno-restrict)
  endif()
  if(DODGE_WERROR)
    target_compile_options(${target} PRIVATE -Werror)
  endif()
endfunction()

# dodge_add_gtest(NAME SOURCES a.cpp b.cpp LIBS dodge::map)
# One test executable; each TEST becomes its own ctest entry. Test data paths come in by
# compile definition so tests do not depend on the working directory.
function(dodge_add_gtest name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} GTest::gtest GTest::gtest_main GTest::gmock)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/tests/support)
  target_compile_definitions(${name} PRIVATE
    DODGE_TEST_DATA_DIR="${PROJECT_SOURCE_DIR}/tests/data"
    DODGE_CONFIGS_DIR="${PROJECT_SOURCE_DIR}/configs")
  dodge_set_warnings(${name})
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)
endfunction()
