# The Slurm test (label slurm): a real munged + slurmctld + slurmd on localhost, started by the
# script from a generated configuration in a temporary folder, runs a 4-shard array of a small
# real sweep through results/slurm/submit.sh and compares the merge with an unsharded sweep.
# Skips (exit 77) with the reason when not root or the Slurm/munge packages are missing.
if(TARGET fingerbench)
  add_test(NAME slurm_array_sweep
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/run.sh
                   --fingerbench $<TARGET_FILE:fingerbench>
                   --sweep ${CMAKE_CURRENT_SOURCE_DIR}/tiny-sweep.yaml
                   --timeout 400)
  set_tests_properties(slurm_array_sweep PROPERTIES LABELS slurm SKIP_RETURN_CODE 77 TIMEOUT 480
                       RESOURCE_LOCK slurm)
endif()
