# The end-to-end farm test on a real one-node Slurm cluster (issue 10). Needs
# root (installs munge/slurm if missing, starts the daemons); fails loudly,
# never skips, when Slurm cannot start. Run alone with: ctest -L slurm
add_test(NAME farm.slurm_turntable
         COMMAND ${CMAKE_SOURCE_DIR}/scripts/slurm-test.sh --snowfx $<TARGET_FILE:snowfx>
                 --scene ${CMAKE_SOURCE_DIR}/tests/data/farm_turntable.json)
set_tests_properties(farm.slurm_turntable PROPERTIES LABELS "slurm;farm" TIMEOUT 900 RUN_SERIAL TRUE)
