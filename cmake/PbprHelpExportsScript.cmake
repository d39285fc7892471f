# Runs PROGRAM --help-man into MAN (and MAN.gz with GZIP) and PROGRAM
# --help-completion bash into COMPLETION (PbprHelpExports.cmake). Each file
# is written beside its place and renamed into it: never half-written.
function(pbpr_run_into output)
  get_filename_component(dir "${output}" DIRECTORY)
  file(MAKE_DIRECTORY "${dir}")
  execute_process(COMMAND ${ARGN} OUTPUT_FILE "${output}.tmp" ERROR_VARIABLE err
                  RESULT_VARIABLE rc)
  if(NOT rc EQUAL 0)
    file(REMOVE "${output}.tmp")
    message(FATAL_ERROR "${ARGN} failed (${rc}): ${err}")
  endif()
  file(RENAME "${output}.tmp" "${output}")
endfunction()

pbpr_run_into("${MAN}" "${PROGRAM}" --help-man)
pbpr_run_into("${COMPLETION}" "${PROGRAM}" --help-completion bash)
if(GZIP)
  # -n: no name or time stamp in the header, so the same page gives the
  # same bytes (reproducible packages).
  pbpr_run_into("${MAN}.gz" "${GZIP}" -9 -n -c "${MAN}")
endif()
