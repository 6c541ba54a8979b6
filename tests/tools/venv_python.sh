# Sourced by the tests that need the project's Python venv (<repo>/.venv, made by
# scripts/bootstrap.sh); $repo must be set.
#   require_venv TEST MODULE...   sets py to the venv's python, or exits 77 (ctest's skip)
#                                 naming what is missing
require_venv() {
  local name=$1
  shift
  py="$repo/.venv/bin/python"
  if [ ! -x "$py" ] || ! "$py" -c "import $(IFS=,; echo "$*")" 2>/dev/null; then
    echo "$name: SKIP: $py with $* is missing (run scripts/bootstrap.sh)"
    exit 77
  fi
}
