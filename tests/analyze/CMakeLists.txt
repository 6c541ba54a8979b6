# Tests of sc_analyze (tools/sc_analyze), label `tools`. Included from tests/CMakeLists.txt
# when the tools are built: sc_analyze and sc_jam must be targets.
set(analyze_src ${CMAKE_CURRENT_SOURCE_DIR})
set(work ${CMAKE_CURRENT_BINARY_DIR}/work)

# writes the hand-made packing files (fixture_file: sc_jam's layout; planted: the fit inputs)
add_executable(sc_analyze_fixtures write_fixtures.cpp fixture_file.cpp planted.cpp spectra.cpp)
target_link_libraries(sc_analyze_fixtures PRIVATE sc_analyze_lib)
# checks an analysis JSON against the planted numbers or a file's own observables
add_executable(sc_analyze_check check_json.cpp)
target_link_libraries(sc_analyze_check PRIVATE sc_analyze_lib)

# the fixtures are written once; the tests that read them depend on this one
add_test(NAME sc_analyze_fixtures COMMAND bash -c "rm -rf '${work}/fixtures' && '$<TARGET_FILE:sc_analyze_fixtures>' '${work}/fixtures'")
set_tests_properties(sc_analyze_fixtures PROPERTIES FIXTURES_SETUP sc_analyze_fixtures)

# the hand packing: z, z_e, f, z_c, dz, p, ... exactly as worked out by hand
add_test(NAME sc_analyze_hand
  COMMAND bash -c "set -e; cd '${work}'
    '$<TARGET_FILE:sc_analyze>' fixtures/hand/hand.h5 --output hand.json --quiet
    '$<TARGET_FILE:sc_analyze_check>' hand hand.json
    '$<TARGET_FILE:sc_analyze>' fixtures/median --output median.json --quiet
    '$<TARGET_FILE:sc_analyze_check>' median median.json")

# planted f_0, t and x come back within their reported errors
add_test(NAME sc_analyze_planted
  COMMAND bash -c "set -e; cd '${work}'
    '$<TARGET_FILE:sc_analyze>' fixtures/planted --output planted.json
    '$<TARGET_FILE:sc_analyze_check>' planted planted.json")

# the planted analysis drawn: every figure, the collapse panels from the fitted (a, b), the
# density of states and mode weights of the planted packings' model spectra, and
# check_plot's comparison of every drawn number with the JSON (needs .venv; else skipped)
set(venv_py ${PROJECT_SOURCE_DIR}/.venv/bin/python)
add_test(NAME sc_analyze_planted_plot
  COMMAND bash -c "set -e; cd '${work}'
    [ -x '${venv_py}' ] && '${venv_py}' -c 'import matplotlib' 2>/dev/null || { echo 'no .venv with matplotlib: skipped'; exit 77; }
    '$<TARGET_FILE:sc_analyze>' fixtures/planted --output planted_plot.json --quiet
    rm -rf planted_fig
    '${venv_py}' '${PROJECT_SOURCE_DIR}/tools/sc_analyze/plot/plot_analysis.py' planted_plot.json --plot planted_fig --quiet
    '${venv_py}' '${PROJECT_SOURCE_DIR}/tools/sc_analyze/plot/check_plot.py' planted_plot.json planted_fig --require phi_alpha,end_fraction,pressure,f_dz,overlap,moduli,collapse,dos,mode_weights")
set_tests_properties(sc_analyze_planted_plot PROPERTIES SKIP_RETURN_CODE 77 FIXTURES_REQUIRED sc_analyze_fixtures
  LABELS tools TIMEOUT 120)

# D(omega), the zero modes and the mode weights against spectrum_check.py's own numpy
# computation (hand, model and one sc_jam spectrum), and an omega2 of the wrong length
add_test(NAME sc_analyze_spectrum
  COMMAND bash ${analyze_src}/spectrum.sh $<TARGET_FILE:sc_jam> $<TARGET_FILE:sc_analyze> ${venv_py} ${work}/fixtures
          ${work}/spectrum)
set_tests_properties(sc_analyze_spectrum PROPERTIES SKIP_RETURN_CODE 77 FIXTURES_REQUIRED sc_analyze_fixtures
  ENVIRONMENT "OMP_NUM_THREADS=1" LABELS tools TIMEOUT 120)

add_test(NAME sc_analyze_bad_input
  COMMAND bash ${analyze_src}/bad_input.sh $<TARGET_FILE:sc_analyze> ${work}/fixtures ${work}/bad)

set_tests_properties(sc_analyze_hand sc_analyze_planted sc_analyze_bad_input PROPERTIES FIXTURES_REQUIRED sc_analyze_fixtures)

# a real sc_jam packing with bulk and shear: observables and moduli as the file has them
add_test(NAME sc_analyze_end_to_end
  COMMAND bash ${analyze_src}/end_to_end.sh $<TARGET_FILE:sc_jam> $<TARGET_FILE:sc_analyze>
          $<TARGET_FILE:sc_analyze_check> ${work}/e2e)
set_tests_properties(sc_analyze_end_to_end PROPERTIES ENVIRONMENT "OMP_NUM_THREADS=1")

set_tests_properties(sc_analyze_fixtures sc_analyze_hand sc_analyze_planted sc_analyze_bad_input sc_analyze_end_to_end
  PROPERTIES LABELS tools TIMEOUT 120)
