# The hardware path builds and links without a physics library: the link closure of fb_core,
# fb_io and fb_hw (every target they pull in, transitively) names no Bullet or FCL, and the
# hw-only test binary (test_hw: fb_hw and GoogleTest) needs no such shared object at run time.
# The closure is worked out here at configure time; the test checks it and the binary's NEEDED.
set(FB_PHYSICS_REGEX "[Bb][Uu][Ll][Ll][Ee][Tt]|LinearMath|[Ff][Cc][Ll]|ccd|octomap|^fb_sim$")

# Appends to `out_var` every link item reachable from `target` ($<LINK_ONLY:x> unwrapped).
function(fb_link_closure target out_var)
  set(seen ${${out_var}})
  set(queue ${target})
  while(queue)
    list(POP_FRONT queue item)
    string(REGEX REPLACE "^\\$<LINK_ONLY:(.*)>$" "\\1" item "${item}")
    if(item IN_LIST seen)
      continue()
    endif()
    list(APPEND seen ${item})
    if(TARGET ${item})
      foreach(prop INTERFACE_LINK_LIBRARIES LINK_LIBRARIES)
        get_target_property(deps ${item} ${prop})
        if(deps)
          list(APPEND queue ${deps})
        endif()
      endforeach()
    endif()
  endwhile()
  set(${out_var} ${seen} PARENT_SCOPE)
endfunction()

if(TARGET test_hw)
  set(FB_HW_CLOSURE "")
  foreach(t fb_core fb_io fb_hw)
    fb_link_closure(${t} FB_HW_CLOSURE)
  endforeach()
  string(REPLACE ";" "|" closure_text "${FB_HW_CLOSURE}")
  find_program(FB_READELF NAMES readelf REQUIRED)
  add_test(NAME hw_links_no_physics
           COMMAND ${CMAKE_COMMAND} "-DCLOSURE=${closure_text}" "-DREGEX=${FB_PHYSICS_REGEX}"
                   -DBINARY=$<TARGET_FILE:test_hw> -DREADELF=${FB_READELF}
                   -P ${CMAKE_CURRENT_LIST_DIR}/check_no_physics.cmake)
  set_tests_properties(hw_links_no_physics PROPERTIES LABELS hw)
endif()
