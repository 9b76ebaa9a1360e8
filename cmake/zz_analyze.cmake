# Sensor selection, seen (issue 5, helper analyze): ./yamabico analyze --policy DIR --out DIR draws the
# greedy action over vision x sonar states and how much it depends on the sonar state.
catkin_install_python(PROGRAMS scripts/yamabico_analyze DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
# Is there a better greedy policy next to a learned one? (a diagnostic, docs/LEARNING.md)
catkin_install_python(PROGRAMS scripts/yamabico_policy_search DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
# The policy-directory reader both import from beside themselves (the devel space runs them from scripts/).
install(FILES scripts/yamabico_policy_dir.py DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})

if(CATKIN_ENABLE_TESTING)
  # The script on synthetic 11 x (4 + 128) policies with known patterns; corrupt policies refused.
  # A plain pytest run (Debian's catkin has no nose here), registered with ctest through catkin.
  catkin_run_tests_target(pytest test_analyze pytest-test_analyze.xml
    COMMAND "/usr/bin/env YAMABICO_POLICY=${CATKIN_DEVEL_PREFIX}/${CATKIN_PACKAGE_BIN_DESTINATION}/yamabico_policy /usr/bin/python3 -m pytest -q -p no:cacheprovider ${PROJECT_SOURCE_DIR}/test/unit/test_analyze.py --junitxml=${CATKIN_TEST_RESULTS_DIR}/${PROJECT_NAME}/pytest-test_analyze.xml")
  # docs/LAUNCH.md is made from the launch files' arguments and kept up to date; every argument has a doc.
  catkin_run_tests_target(pytest test_launch_doc pytest-test_launch_doc.xml
    COMMAND "/usr/bin/python3 -m pytest -q -p no:cacheprovider ${PROJECT_SOURCE_DIR}/test/unit/test_launch_doc.py --junitxml=${CATKIN_TEST_RESULTS_DIR}/${PROJECT_NAME}/pytest-test_launch_doc.xml")
  # robot.launch's env-loader for remote_host: sources its workspace, runs the command; named by default.
  catkin_run_tests_target(pytest test_env_loader pytest-test_env_loader.xml
    COMMAND "/usr/bin/python3 -m pytest -q -p no:cacheprovider ${PROJECT_SOURCE_DIR}/test/unit/test_env_loader.py --junitxml=${CATKIN_TEST_RESULTS_DIR}/${PROJECT_NAME}/pytest-test_env_loader.xml")
  # The search on the shipped policy and the rostest's 20 scenarios: never worse, reproduced by evaluate.
  catkin_run_tests_target(pytest test_policy_search pytest-test_policy_search.xml
    COMMAND "/usr/bin/env YAMABICO_EVALUATE=${CATKIN_DEVEL_PREFIX}/${CATKIN_PACKAGE_BIN_DESTINATION}/yamabico_evaluate YAMABICO_POLICY=${CATKIN_DEVEL_PREFIX}/${CATKIN_PACKAGE_BIN_DESTINATION}/yamabico_policy /usr/bin/python3 -m pytest -q -p no:cacheprovider ${PROJECT_SOURCE_DIR}/test/unit/test_policy_search.py --junitxml=${CATKIN_TEST_RESULTS_DIR}/${PROJECT_NAME}/pytest-test_policy_search.xml"
    DEPENDENCIES yamabico_evaluate yamabico_policy)
endif()
