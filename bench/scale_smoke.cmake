# bench_scale_smoke: one tiny scale row (a child process) must come back with
# its first-frame time and peak RSS in the JSON.
#   cmake -DBENCH=path/to/pbpr-bench -P scale_smoke.cmake
execute_process(
  COMMAND "${BENCH}" --scale 200k --scale-only --frames 2 --warmup 1 --width 128 --height 128
          --no-data --json
  OUTPUT_VARIABLE out
  ERROR_VARIABLE err
  RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "pbpr-bench exited with ${rc}:\n${err}")
endif()
string(JSON rows ERROR_VARIABLE jsonError LENGTH "${out}" rows)
if(jsonError OR NOT rows EQUAL 1)
  message(FATAL_ERROR "expected one row in the JSON (${jsonError}):\n${out}\n${err}")
endif()
foreach(key kind points first_frame_ms peak_rss_mb median_ms coverage)
  string(JSON ${key} ERROR_VARIABLE jsonError GET "${out}" rows 0 ${key})
  if(jsonError)
    message(FATAL_ERROR "the scale row has no ${key}: ${jsonError}\n${out}")
  endif()
endforeach()
if(NOT kind STREQUAL "scale" OR NOT points EQUAL 200000)
  message(FATAL_ERROR "expected the builtin:dense:200k scale row, got ${kind} with ${points} points")
endif()
foreach(key first_frame_ms peak_rss_mb median_ms coverage)
  if(NOT ${key} GREATER 0)
    message(FATAL_ERROR "${key} is ${${key}}, expected > 0\n${out}")
  endif()
endforeach()
message(STATUS "scale row: first frame ${first_frame_ms} ms, peak RSS ${peak_rss_mb} MB, "
               "median ${median_ms} ms, coverage ${coverage}")

# The same document drawn by --plot-from (nothing measured again).
get_filename_component(dir "${BENCH}" DIRECTORY)
set(json "${dir}/scale_smoke.json")
set(plot "${dir}/scale_smoke.png")
file(WRITE "${json}" "${out}")
file(REMOVE "${plot}")
execute_process(COMMAND "${BENCH}" --plot "${plot}" --plot-from "${json}"
  ERROR_VARIABLE err RESULT_VARIABLE rc)
if(NOT rc EQUAL 0 OR NOT EXISTS "${plot}")
  message(FATAL_ERROR "--plot-from exited with ${rc} and wrote no ${plot}:\n${err}")
endif()
