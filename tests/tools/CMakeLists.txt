# End-to-end tests of sc_jam (included from tests/CMakeLists.txt when SCPACK_ENABLE_TOOLS).
set(tools_src ${CMAKE_CURRENT_SOURCE_DIR})
set(work ${CMAKE_CURRENT_BINARY_DIR}/work)

add_executable(sc_jam_h5_roundtrip h5_roundtrip.cpp)
target_link_libraries(sc_jam_h5_roundtrip PRIVATE sc_jam_front scpack::scpack)
add_executable(sc_jam_h5_compare h5_compare.cpp)
target_link_libraries(sc_jam_h5_compare PRIVATE sc_jam_front)

add_test(NAME sc_jam_bad_configs
  COMMAND bash ${tools_src}/bad_configs.sh $<TARGET_FILE:sc_jam> ${tools_src}/bad_configs.txt ${work}/bad)

add_test(NAME sc_jam_cli
  COMMAND bash -c "set -e; cd '${work}' 2>/dev/null || mkdir -p '${work}' && cd '${work}'
    '$<TARGET_FILE:sc_jam>' --help | grep -q min_box_over_length
    '$<TARGET_FILE:sc_jam>' --print-default-config > default.json
    '$<TARGET_FILE:sc_jam>' --print-default-config | grep -q _doc
    printf '{\"scene\":{\"n\":128,\"alpha\":2,\"large_fraction\":0,\"phi\":0.75},\"output\":{\"path\":\"cli.h5\"}}' > cli.json
    '$<TARGET_FILE:sc_jam>' cli.json --json --threads 1 > cli_summary.json
    grep -q '\"status\":\"converged\"' cli_summary.json
    test -f cli.h5
    ! '$<TARGET_FILE:sc_jam>' --no-such-flag 2>/dev/null
    '$<TARGET_FILE:sc_jam>' --no-such-flag 2>/dev/null || test $? -eq 2")

# the README's config table is the one sc_jam generates from its key table (docs stay true)
add_test(NAME sc_jam_readme_table
  COMMAND bash -c "set -e; '$<TARGET_FILE:sc_jam>' --print-config-reference > '${CMAKE_CURRENT_BINARY_DIR}/reference.md'
    missing=$(grep -v -x -F -f '${scpack_SOURCE_DIR}/README.md' '${CMAKE_CURRENT_BINARY_DIR}/reference.md' || true)
    if [ -n \"$missing\" ]; then echo \"README.md lacks these lines of sc_jam --print-config-reference:\"; echo \"$missing\"; exit 1; fi")

# write a tiny packing, then read it back with our own reader
add_test(NAME sc_jam_h5_roundtrip
  COMMAND bash -c "set -e; mkdir -p '${work}/rt' && cd '${work}/rt'
    printf '{\"scene\":{\"n\":128,\"alpha\":2,\"large_fraction\":0,\"phi\":0.75,\"seed\":3}}' > cfg.json
    '$<TARGET_FILE:sc_jam>' cfg.json --output rt.h5 --quiet --threads 1
    '$<TARGET_FILE:sc_jam_h5_roundtrip>' rt.h5")

add_test(NAME sc_jam_kill_resume
  COMMAND bash ${tools_src}/kill_resume.sh $<TARGET_FILE:sc_jam> $<TARGET_FILE:sc_jam_h5_compare> ${work}/resume)

add_test(NAME sc_jam_consumer
  COMMAND bash ${tools_src}/consumer.sh ${PROJECT_BINARY_DIR} ${tools_src}/consumer ${work}/consumer)

set_tests_properties(sc_jam_bad_configs sc_jam_cli sc_jam_readme_table sc_jam_h5_roundtrip sc_jam_kill_resume sc_jam_consumer
  PROPERTIES LABELS tools TIMEOUT 120)
set_tests_properties(sc_jam_consumer PROPERTIES ENVIRONMENT "OMP_NUM_THREADS=1")
