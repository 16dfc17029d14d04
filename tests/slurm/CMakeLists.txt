# Studies on a real Slurm (issue 27): each test starts its own private single-node Slurm
# (tests/support/private_slurm.sh: munged, slurmctld, slurmd from a generated slurm.conf in the
# test's directory, as root) and stops it by pid, also when the test fails. RUN_SERIAL: each
# Slurm schedules on every core of the machine.
foreach(name study race faults atomistic)
  add_test(NAME Slurm.${name}
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/slurm_${name}_test.sh $<TARGET_FILE:delam>
            ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/slurm-tests/${name})
  set_tests_properties(Slurm.${name} PROPERTIES LABELS slurm RUN_SERIAL TRUE PROCESSORS 2)
endforeach()
set_tests_properties(Slurm.study Slurm.race Slurm.atomistic PROPERTIES TIMEOUT 600)
set_tests_properties(Slurm.faults PROPERTIES TIMEOUT 1200)
