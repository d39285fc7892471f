# pbpr_help_exports(TARGET)
#
# The man page and the bash completion of program TARGET, written by running
# it after each build of it (`TARGET --help-man`, `TARGET --help-completion
# bash`: common/help_export.h), so that they come from the same option tables
# as its --help:
#   build/man/TARGET.1 (and TARGET.1.gz, as Debian installs man pages)
#     installed into share/man/man1
#   build/completion/TARGET
#     installed into share/bash-completion/completions (where bash-completion
#     finds it the first time TARGET is completed)
# The custom target TARGET-help-exports is part of `all`.
set(_PBPR_HELP_EXPORTS_SCRIPT "${CMAKE_CURRENT_LIST_DIR}/PbprHelpExportsScript.cmake")
find_program(PBPR_GZIP gzip)

function(pbpr_help_exports target)
  set(man "${PROJECT_BINARY_DIR}/man/${target}.1")
  set(completion "${PROJECT_BINARY_DIR}/completion/${target}")
  set(outputs "${man}" "${completion}")
  set(installed_man "${man}")
  if(PBPR_GZIP)
    list(APPEND outputs "${man}.gz")
    set(installed_man "${man}.gz")
  endif()
  add_custom_command(
    OUTPUT ${outputs}
    COMMAND ${CMAKE_COMMAND} "-DPROGRAM=$<TARGET_FILE:${target}>" "-DMAN=${man}"
            "-DCOMPLETION=${completion}" "-DGZIP=${PBPR_GZIP}" -P "${_PBPR_HELP_EXPORTS_SCRIPT}"
    DEPENDS ${target} "${_PBPR_HELP_EXPORTS_SCRIPT}"
    COMMENT "Writing the man page and bash completion of ${target}"
    VERBATIM)
  add_custom_target(${target}-help-exports ALL DEPENDS ${outputs})
  install(FILES "${installed_man}" DESTINATION ${CMAKE_INSTALL_MANDIR}/man1)
  install(FILES "${completion}" DESTINATION ${CMAKE_INSTALL_DATADIR}/bash-completion/completions)
endfunction()
