# The top-level README's commands, run as written (docs/testing.md): the set-up and test
# commands checked against .ci/run, the others run in a scratch folder. Needs the venv of
# scripts/bootstrap.sh (.venv); exit 77 (skipped) without it. ~30 s here, most of it the picture.
if(TARGET sc_jam)
  add_test(NAME readme_commands
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/readme_commands.sh ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR}
            ${CMAKE_CURRENT_BINARY_DIR}/work)
  set_tests_properties(readme_commands PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300 LABELS docs)
endif()
