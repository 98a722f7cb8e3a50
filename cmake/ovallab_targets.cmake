# Build settings of ovallab's own targets, per target rather than global (a dependency built in
# the same tree keeps its own flags).

# ovallab_options: reproducible floating point and the warnings, for every ovallab target
add_library(ovallab_options INTERFACE)
# no fused multiply-add contraction and no fast-math: the same bits on every build
target_compile_options(ovallab_options INTERFACE -ffp-contract=off -fno-fast-math -Wall -Wextra -Wpedantic
                       $<$<BOOL:${OVALLAB_WERROR}>:-Werror>)

# the whole-build sanitizers of OVALLAB_ASAN / OVALLAB_TSAN (one at a time)
if(OVALLAB_ASAN AND OVALLAB_TSAN)
  message(FATAL_ERROR "OVALLAB_ASAN and OVALLAB_TSAN cannot be combined: build them in two build directories")
endif()
if(OVALLAB_ASAN)
  target_compile_options(ovallab_options INTERFACE -fsanitize=address,undefined -fno-omit-frame-pointer)
  target_link_options(ovallab_options INTERFACE -fsanitize=address,undefined)
elseif(OVALLAB_TSAN)
  target_compile_options(ovallab_options INTERFACE -fsanitize=thread -fno-omit-frame-pointer)
  target_link_options(ovallab_options INTERFACE -fsanitize=thread)
endif()
set(OVALLAB_SANITIZED_BUILD $<OR:$<BOOL:${OVALLAB_ASAN}>,$<BOOL:${OVALLAB_TSAN}>>)

# ovallab_sanitized_copy(TARGET SUFFIX FLAGS...): a copy of the static library TARGET built from
# the same sources with extra compile and link flags; the ovallab libraries it links are
# replaced by their copies with the same SUFFIX, which must be made first. So a test can run
# the engine under ThreadSanitizer in an ordinary build, without a second list of sources.
function(ovallab_sanitized_copy target suffix)
  get_target_property(sources ${target} SOURCES)
  get_target_property(dir ${target} SOURCE_DIR)
  set(abs)
  foreach(s IN LISTS sources)
    if(IS_ABSOLUTE "${s}")
      list(APPEND abs "${s}")
    else()
      list(APPEND abs "${dir}/${s}")
    endif()
  endforeach()
  set(copy ${target}${suffix})
  add_library(${copy} STATIC ${abs})
  foreach(prop INCLUDE_DIRECTORIES INTERFACE_INCLUDE_DIRECTORIES COMPILE_DEFINITIONS
               INTERFACE_COMPILE_DEFINITIONS COMPILE_FEATURES INTERFACE_COMPILE_FEATURES)
    get_target_property(v ${target} ${prop})
    if(v)
      set_target_properties(${copy} PROPERTIES ${prop} "${v}")
    endif()
  endforeach()
  foreach(prop LINK_LIBRARIES INTERFACE_LINK_LIBRARIES)
    get_target_property(libs ${target} ${prop})
    if(libs)
      set(mapped)
      foreach(l IN LISTS libs)
        if(TARGET ${l}${suffix})
          list(APPEND mapped ${l}${suffix})
        else()
          list(APPEND mapped ${l})
        endif()
      endforeach()
      set_target_properties(${copy} PROPERTIES ${prop} "${mapped}")
    endif()
  endforeach()
  get_target_property(deps ${target} MANUALLY_ADDED_DEPENDENCIES)
  if(deps)
    add_dependencies(${copy} ${deps})
  endif()
  target_compile_options(${copy} PRIVATE ${ARGN})
  target_link_options(${copy} INTERFACE ${ARGN})
endfunction()
