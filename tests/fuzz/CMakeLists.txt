# Fuzzing of the case parser and schema (docs/case_files.md, "Fuzzing").
# The parser's own sources are compiled into the targets, so that a libFuzzer build
# instruments exactly the code under test. The schema takes its choices from the model
# registries (docs/architecture.md), which come from the libraries of afloc_app; the linker
# takes the parser from the fuzzers' own objects.
set(afloc_parser_sources
  ${PROJECT_SOURCE_DIR}/cpp/io/namelist.cpp
  ${PROJECT_SOURCE_DIR}/cpp/io/case_schema.cpp
  ${PROJECT_SOURCE_DIR}/cpp/io/diagnostic.cpp
  ${PROJECT_SOURCE_DIR}/cpp/io/number_format.cpp
  ${PROJECT_SOURCE_DIR}/cpp/io/utf8.cpp
  ${PROJECT_SOURCE_DIR}/cpp/app/case_definition.cpp)

# Under any compiler: the seed corpus (and the shipped cases) replayed through the oracles. It
# needs no instrumentation of its own, so it takes the parser from afloc_app's libraries (in a
# sanitized build they are instrumented like everything else) instead of compiling it again.
add_executable(fuzz_corpus_replay replay_corpus.cpp fuzz_case_parser.cpp)
target_link_libraries(fuzz_corpus_replay PRIVATE afloc_app)
target_compile_options(fuzz_corpus_replay PRIVATE ${AFLOC_WARNINGS})
add_test(NAME fuzz.case_parser_corpus
  COMMAND fuzz_corpus_replay ${CMAKE_CURRENT_SOURCE_DIR}/corpus ${PROJECT_SOURCE_DIR}/cases)
set_tests_properties(fuzz.case_parser_corpus PROPERTIES LABELS unit)

# With clang and libFuzzer: the fuzzer itself (run by hand, see docs/case_files.md).
if(CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  include(CheckCXXSourceCompiles)
  set(CMAKE_REQUIRED_FLAGS "-fsanitize=fuzzer")
  set(CMAKE_REQUIRED_LINK_OPTIONS "-fsanitize=fuzzer")
  check_cxx_source_compiles(
    "#include <cstdint>\n#include <cstddef>\nextern \"C\" int LLVMFuzzerTestOneInput(const std::uint8_t*, std::size_t) { return 0; }"
    AFLOC_HAVE_LIBFUZZER)
  unset(CMAKE_REQUIRED_FLAGS)
  unset(CMAKE_REQUIRED_LINK_OPTIONS)
  if(AFLOC_HAVE_LIBFUZZER)
    add_executable(fuzz_case_parser fuzz_case_parser.cpp ${afloc_parser_sources})
    target_link_libraries(fuzz_case_parser PRIVATE afloc_app)
    target_compile_options(fuzz_case_parser PRIVATE -fsanitize=fuzzer,address,undefined,float-cast-overflow
                                                    -fno-sanitize-recover=all -g -O2)
    target_link_options(fuzz_case_parser PRIVATE -fsanitize=fuzzer,address,undefined,float-cast-overflow)
    # The same without the sanitizers, several times faster: for long runs of the oracles.
    add_executable(fuzz_case_parser_plain fuzz_case_parser.cpp ${afloc_parser_sources})
    target_link_libraries(fuzz_case_parser_plain PRIVATE afloc_app)
    target_compile_options(fuzz_case_parser_plain PRIVATE -fsanitize=fuzzer -g -O2)
    target_link_options(fuzz_case_parser_plain PRIVATE -fsanitize=fuzzer)
  endif()
endif()
