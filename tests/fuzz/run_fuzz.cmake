# Runs one libFuzzer target for a bounded time on a fresh copy of its seed
# corpus (so the source tree is never written to); fails on any finding.
#   cmake -DFUZZER=<exe> -DSEEDS=<corpus dir> -DWORK=<scratch dir> -DSECONDS=<n>
#         -DRSS_MB=<n> -P run_fuzz.cmake
# The inputs libFuzzer adds land in WORK/corpus; a crashing, leaking or
# hanging input is written to WORK/ as crash-*, leak-*, timeout-* or oom-*.
foreach(var FUZZER SEEDS WORK SECONDS RSS_MB)
  if(NOT DEFINED ${var})
    message(FATAL_ERROR "run_fuzz.cmake: -D${var}=... missing")
  endif()
endforeach()

file(REMOVE_RECURSE ${WORK})
file(MAKE_DIRECTORY ${WORK})
file(COPY ${SEEDS}/ DESTINATION ${WORK}/corpus)

execute_process(
  COMMAND ${FUZZER} ${WORK}/corpus -max_total_time=${SECONDS} -timeout=10
          -rss_limit_mb=${RSS_MB} -artifact_prefix=${WORK}/ -print_final_stats=1
  WORKING_DIRECTORY ${WORK}
  RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  file(GLOB artifacts ${WORK}/crash-* ${WORK}/leak-* ${WORK}/timeout-* ${WORK}/oom-*
       ${WORK}/slow-unit-*)
  message(FATAL_ERROR "fuzz finding (exit code ${rc}); reproduce with: ${FUZZER} <input>; "
                      "inputs: ${artifacts}")
endif()
