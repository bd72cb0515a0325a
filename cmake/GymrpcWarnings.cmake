# gymrpc_set_warnings(target): the project's warning flags, kept in one place.
function(gymrpc_set_warnings target)
  # -Wno-missing-field-initializers: GCC 12 warns on designated initializers that leave
  # defaulted members out, which is how options structs are meant to be used here.
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wnon-virtual-dtor
                                           -Wno-missing-field-initializers)
  # Clang (the fuzz build) has no -Wshadow=local, and its -Wshadow also flags members.
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    target_compile_options(${target} PRIVATE -Wshadow=local)
  endif()
  if(GYMRPC_WERROR)
    target_compile_options(${target} PRIVATE -Werror)
  endif()
endfunction()
