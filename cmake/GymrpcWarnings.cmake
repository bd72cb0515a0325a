# gymrpc_set_warnings(target): the project's warning flags, kept in one place.
function(gymrpc_set_warnings target)
  # -Wno-missing-field-initializers: GCC 12 warns on designated initializers that leave
  # defaulted members out, which is how options structs are meant to be used here.
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wshadow=local
                                           -Wnon-virtual-dtor -Wno-missing-field-initializers)
  if(GYMRPC_WERROR)
    target_compile_options(${target} PRIVATE -Werror)
  endif()
endfunction()
