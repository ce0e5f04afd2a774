# Tests of the sphkit command and its output (label cli); the scene loader's own tests are in
# tests/unit/scene_test.cpp.

# End-to-end tests of the sphkit command (tests/cli/cli_test.py), each case one CTest test. They
# read the output back with independent tools, which cli_setup_tools installs when missing
# (meshio into .venv; splashsurf with cargo, minutes the first time, hence its long timeout).
set(SPH_VENV_PYTHON ${PROJECT_SOURCE_DIR}/.venv/bin/python)
add_test(NAME cli_setup_tools COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/setup_tools.sh)
set_tests_properties(cli_setup_tools PROPERTIES FIXTURES_SETUP cli_tools LABELS cli TIMEOUT 3600)
foreach(case VersionHelpUsage BrokenScenes EveryScene RoundTrip Splashsurf ResumeBitwise ResumeManifest FountainCount
        Divergence InterruptAndOutputFolder SolidForces)
  add_test(NAME cli.${case}
           COMMAND ${SPH_VENV_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/cli_test.py --sphkit $<TARGET_FILE:sphkit> ${case})
  set_tests_properties(cli.${case} PROPERTIES FIXTURES_REQUIRED cli_tools LABELS cli TIMEOUT 300 SKIP_RETURN_CODE 77)
endforeach()
