# fingerbench_module(TARGET PUBLIC_DEPS ...): a library from src/*.cpp with public headers in
# include/fingerbench/<module>/. A module with no sources yet is an interface library.
function(fingerbench_module target)
  cmake_parse_arguments(M "" "" "PUBLIC_DEPS" ${ARGN})
  file(GLOB srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
  if(srcs)
    add_library(${target} ${srcs})
    target_include_directories(${target} PUBLIC include)
    target_link_libraries(${target} PUBLIC ${M_PUBLIC_DEPS} PRIVATE fingerbench_options)
    target_compile_definitions(${target} PRIVATE FINGERBENCH_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                               FINGERBENCH_VERSION="${PROJECT_VERSION}")
  else()
    add_library(${target} INTERFACE)
    target_include_directories(${target} INTERFACE include)
    target_link_libraries(${target} INTERFACE ${M_PUBLIC_DEPS})
  endif()
endfunction()
