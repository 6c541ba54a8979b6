#!/usr/bin/env bash
# Analyse a campaign's workspace with sc_analyze and draw its figures.
#   campaigns/small/analyze.sh [SC_ANALYZE]
# SC_ANALYZE defaults to $SCPACK_SC_ANALYZE, else <repo>/build/tools/sc_analyze/sc_analyze.
# The project folder is $SCPACK_CAMPAIGN_ROOT, else this folder. Writes
#   <project>/results/analysis.json   (sc_analyze's JSON; its summary goes to results/summary.txt too)
#   <project>/results/plots/          (plot_analysis.py: PNG + PDF per figure, plotted.json)
# Unconverged packings are skipped by sc_analyze (one line each); set SCPACK_PLOT=0 to skip figures.
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
repo="$(cd "$here/../.." && pwd)"
analyze="${1:-${SCPACK_SC_ANALYZE:-$repo/build/tools/sc_analyze/sc_analyze}}"
root="${SCPACK_CAMPAIGN_ROOT:-$here}"
py="${SCPACK_PYTHON:-$repo/.venv/bin/python}"
mkdir -p "$root/results"
"$analyze" "$root/workspace" --output "$root/results/analysis.json" | tee "$root/results/summary.txt"
if [ "${SCPACK_PLOT:-1}" != 0 ]; then
  "$py" "$repo/tools/sc_analyze/plot/plot_analysis.py" "$root/results/analysis.json" --plot "$root/results/plots" --quiet
  echo "figures: $root/results/plots"
fi
