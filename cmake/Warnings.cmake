# Project-wide warning and sanitizer flags, applied through an interface target so that
# third-party headers (Bullet, FCL) stay outside -Werror via SYSTEM includes.
add_library(fingerbench_options INTERFACE)
target_compile_options(fingerbench_options INTERFACE
  -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion -Wnon-virtual-dtor
  -Wold-style-cast -Woverloaded-virtual -Wnull-dereference -Wimplicit-fallthrough)
# GCC 12 reports false -Wrestrict positives on std::string operator+ at -O2 (GCC bug 105329).
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
  target_compile_options(fingerbench_options INTERFACE -Wno-restrict)
endif()
if(FINGERBENCH_WERROR)
  target_compile_options(fingerbench_options INTERFACE -Werror)
endif()
# Determinism: never let the compiler contract a*b+c into FMA differently between builds.
target_compile_options(fingerbench_options INTERFACE -ffp-contract=off)
if(FINGERBENCH_SANITIZE)
  target_compile_options(fingerbench_options INTERFACE -fsanitize=address,undefined -fno-omit-frame-pointer
                                                       -fno-sanitize-recover=all)
  target_link_options(fingerbench_options INTERFACE -fsanitize=address,undefined)
endif()
