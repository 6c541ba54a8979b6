#!/usr/bin/env bash
# The top-level README's commands, run as written (docs/testing.md, "The README's commands").
#   readme_commands.sh SOURCE_DIR BUILD_DIR WORK_DIR
# The fenced block after `<!-- ci: setup -->`: its part before `&&` must be a line of .ci/run
# (CI ran it already), the rest is run. After `<!-- ci: test -->`: must be a line of .ci/run (not
# run: it would run this test). After `<!-- ci: run -->`: run, an sh block with bash, a python
# block with the repository's .venv/bin/python. After `<!-- ci: output -->`: every line of the
# block but the timing line (`steps N, S s (...)`) must be a line the block before printed. Every block runs in WORK_DIR, where `build` is
# BUILD_DIR and `.venv` the repository's venv, in the README's order. Exit 77 (skipped) without
# the venv.
set -euo pipefail
src=$(cd "$1" && pwd); build=$(cd "$2" && pwd); work=$3
readme=$src/README.md ci=$src/.ci/run
fail() { echo "readme_commands: $*" >&2; exit 1; }

if [ ! -x "$src/.venv/bin/python" ]; then
  echo "readme_commands: no $src/.venv (scripts/bootstrap.sh makes it): skipped"; exit 77
fi

# split the marked blocks into files: NN.KIND.LANG, in the README's order
rm -rf "$work"; mkdir -p "$work/blocks"
awk -v out="$work/blocks" '
  /^<!-- ci: [a-z]+ -->$/ { kind = $3; next }
  kind != "" && !inblock && /^```/ { lang = substr($0, 4); if (lang == "") lang = "sh"
                                     n++; file = sprintf("%s/%02d.%s.%s", out, n, kind, lang)
                                     inblock = 1; printf "" > file; next }
  inblock && /^```$/ { inblock = 0; kind = ""; close(file); next }
  inblock { print > file }
  kind != "" && !inblock && NF > 0 { printf "README.md:%d: text between <!-- ci: %s --> and its block\n", NR, kind > "/dev/stderr"; exit 3 }
' "$readme" || fail "malformed <!-- ci: --> marker"

count() { ls "$work/blocks" | grep -c "\.$1\." || true; }
[ "$(count setup)" = 1 ] || fail "README.md needs exactly one <!-- ci: setup --> block, has $(count setup)"
[ "$(count test)" = 1 ] || fail "README.md needs exactly one <!-- ci: test --> block, has $(count test)"
[ "$(count run)" -ge 1 ] || fail "README.md has no <!-- ci: run --> block"

in_ci() { grep -q -x -F -- "$1" "$ci" || fail "README's '$1' is not a line of .ci/run"; }

ln -s "$build" "$work/build"
ln -s "$src/.venv" "$work/.venv"
export OMP_NUM_THREADS=1
for b in "$work"/blocks/*; do
  name=$(basename "$b"); kind=$(echo "$name" | cut -d. -f2); lang=$(echo "$name" | cut -d. -f3)
  case $kind.$lang in
    setup.sh)
      [ "$(wc -l < "$b")" = 1 ] || fail "the setup block is not one line"
      line=$(cat "$b"); first=${line%% && *}; rest=${line#* && }
      [ "$first" != "$line" ] || fail "the setup block '$line' has no '&&' between set-up and job"
      in_ci "$first"
      echo "== setup: '$first' is .ci/run's; running: $rest"
      (cd "$work" && bash -euo pipefail -c "$rest") > "$work/last.out" 2>&1 || { cat "$work/last.out"; fail "'$rest' failed"; }
      cat "$work/last.out"
      ;;
    test.sh)
      [ "$(wc -l < "$b")" = 1 ] || fail "the test block is not one line"
      in_ci "$(cat "$b")"
      echo "== test: '$(cat "$b")' is .ci/run's (not run here)"
      ;;
    run.sh)
      echo "== run ($name):"; cat "$b"
      (cd "$work" && bash -euo pipefail "$b") > "$work/last.out" 2>&1 || { cat "$work/last.out"; fail "block $name failed"; }
      cat "$work/last.out"
      ;;
    run.python)
      echo "== run ($name):"; cat "$b"
      (cd "$work" && "$src/.venv/bin/python" "$b") > "$work/last.out" 2>&1 || { cat "$work/last.out"; fail "block $name failed"; }
      cat "$work/last.out"
      ;;
    output.*)
      missing=$(grep -v -E '^  steps [0-9]+, ' "$b" | grep -v -x -F -f "$work/last.out" || true)
      [ -z "$missing" ] || fail "README's output block $name shows lines the command did not print:
$missing
(a change of the code changed the default scene's packing: paste the summary above into README.md)"
      echo "== output ($name): the lines the README shows were printed"
      ;;
    *) fail "block $name: no rule for <!-- ci: $kind --> with language '$lang'" ;;
  esac
done
echo "readme_commands: $(ls "$work/blocks" | wc -l) blocks checked or run"
