# pbpr_warnings(target): the project's warning set, applied to our own code
# only (generated glue such as the GL loader is left alone).
function(pbpr_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor)
  if(PBPR_WERROR)
    target_compile_options(${target} PRIVATE -Werror)
  endif()
endfunction()
