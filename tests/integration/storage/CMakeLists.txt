# Storage and I/O faults (S38) and recordings cut short (S32): a full disk during hesa run and
# hesa sim, outputs that would overwrite an input or an existing file, and the replay of a run
# that was killed. The full-disk tests mount a small tmpfs (they run as root, as CI does; without
# the right to mount they fail and say so, they never skip).
set(storage_env HESA=$<TARGET_FILE:hesa> HESA_SOURCE_DIR=${PROJECT_SOURCE_DIR})
foreach(t S38_disk_full_during_run S38_disk_full_during_sim S38_outputs_never_overwrite
    S32_replay_after_sigkill)
  add_test(NAME ${t} COMMAND env ${storage_env} bash ${CMAKE_CURRENT_SOURCE_DIR}/${t}.sh)
  set_tests_properties(${t} PROPERTIES LABELS integration TIMEOUT 240 RUN_SERIAL TRUE)
endforeach()
# The soak test's short form (scripts/soak-run.sh; the 30-minute form's figures are in
# BENCHMARKS.md): 100 s of hesa run with recording and a monitor, the disk filled at 40 s.
add_test(NAME S38_soak_short_disk_filled
  COMMAND bash ${PROJECT_SOURCE_DIR}/scripts/soak-run.sh $<TARGET_FILE:hesa> 100 40)
set_tests_properties(S38_soak_short_disk_filled PROPERTIES LABELS integration TIMEOUT 300
  RUN_SERIAL TRUE)
