# The cluster recipes of docs/cluster.md, run or checked for real: a Slurm
# job array on a one-node cluster the test starts (root only; skipped
# otherwise), and the Kubernetes manifests checked offline.
# Debian's python3-yaml is for /usr/bin/python3, which another python3 first
# on PATH (pyenv, a venv) may not see.
find_program(STRIDER_SYSTEM_PYTHON3 python3 PATHS /usr/bin NO_DEFAULT_PATH)
find_program(STRIDER_SYSTEM_PYTHON3 python3 REQUIRED)  # scripts/install-deps.sh installs it
add_test(NAME cluster_docs
         COMMAND ${STRIDER_SYSTEM_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/check_cluster_files.py docs ${PROJECT_SOURCE_DIR})
set_tests_properties(cluster_docs PROPERTIES TIMEOUT 30)
add_test(NAME cluster_k8s_manifests
         COMMAND ${STRIDER_SYSTEM_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/check_cluster_files.py k8s ${PROJECT_SOURCE_DIR}
                 $<TARGET_FILE:strider-client> $<TARGET_FILE:strider-server>)
set_tests_properties(cluster_k8s_manifests PROPERTIES TIMEOUT 30 SKIP_RETURN_CODE 77)
# The script's own waits end well before TIMEOUT, so its cleanup always runs.
add_test(NAME cluster_slurm
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/slurm_test.sh ${PROJECT_SOURCE_DIR}/scripts/slurm/strider-clients.sbatch
                 $<TARGET_FILE:strider> $<TARGET_FILE:strider-server> $<TARGET_FILE:strider-client>
                 ${PROJECT_SOURCE_DIR}/models/test-biped.xml)
set_tests_properties(cluster_slurm PROPERTIES TIMEOUT 400 SKIP_RETURN_CODE 77)
