# bench_load_smoke: the load rows of a small cloud must come back with a
# load rate and a first frame for LAS, LAZ and E57, and LAZ's ratio to LAS.
#   cmake -DBENCH=path/to/pbpr-bench -P load_smoke.cmake
execute_process(
  COMMAND "${BENCH}" --load-input builtin:dense:100k --load-runs 1 --scale-only --no-data
          --popping-frames 0 --width 64 --height 64 --json
  OUTPUT_VARIABLE out
  ERROR_VARIABLE err
  RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "pbpr-bench exited with ${rc}:\n${err}")
endif()
string(JSON rows ERROR_VARIABLE jsonError LENGTH "${out}" load rows)
if(jsonError OR NOT rows EQUAL 3)
  message(FATAL_ERROR "expected three load rows in the JSON (${jsonError}):\n${out}\n${err}")
endif()
foreach(i 0 1 2)
  string(JSON format GET "${out}" load rows ${i} format)
  foreach(key points mpps load_cpu_ms first_frame_ms)
    string(JSON value ERROR_VARIABLE jsonError GET "${out}" load rows ${i} ${key})
    if(jsonError OR NOT value GREATER 0)
      message(FATAL_ERROR "the ${format} load row's ${key} is '${value}' ${jsonError}\n${out}")
    endif()
  endforeach()
  message(STATUS "${format}: ${value} ms first frame")
endforeach()
string(JSON ratio GET "${out}" load laz_over_las_first_frame)
if(NOT ratio GREATER 0)
  message(FATAL_ERROR "no first-frame ratio: ${ratio}\n${out}")
endif()
message(STATUS "first frame LAZ / LAS: ${ratio}")
