#!/usr/bin/env bash
# Every malformed config of bad_configs.txt: exit code 2, a one-line message naming the
# field, and no file created or changed (a sentinel packing.h5 must survive untouched).
set -u
sc_jam=$1 table=$2 work=$3
rm -rf "$work" && mkdir -p "$work" && cd "$work" || exit 1
fails=0 count=0
while IFS=$'\t' read -r expect cfg; do
  [[ -z "$expect" || "$expect" == \#* ]] && continue
  count=$((count + 1))
  rm -rf case && mkdir case && cd case
  printf '%s\n' "$cfg" > cfg.json
  echo sentinel > packing.h5
  before=$(ls -A | sort | tr '\n' ' ')
  "$sc_jam" cfg.json --quiet > out.txt 2> err.txt
  rc=$?
  after=$(ls -A | grep -v -e '^out.txt$' -e '^err.txt$' | sort | tr '\n' ' ')
  msg=$(cat err.txt)
  lines=$(wc -l < err.txt)
  if [[ $rc -ne 2 ]]; then echo "FAIL [$cfg]: exit code $rc, expected 2 ($msg)"; fails=$((fails + 1))
  elif [[ "$msg" != *"$expect"* ]]; then echo "FAIL [$cfg]: message '$msg' lacks '$expect'"; fails=$((fails + 1))
  elif [[ $lines -ne 1 ]]; then echo "FAIL [$cfg]: message is $lines lines"; fails=$((fails + 1))
  elif [[ "$before" != "$after" || "$(cat packing.h5)" != sentinel ]]; then echo "FAIL [$cfg]: files touched: $after"; fails=$((fails + 1))
  else echo "ok   [$cfg] -> $msg"; fi
  cd ..
done < "$table"
echo "$count cases, $fails failures"
[[ $count -ge 15 && $fails -eq 0 ]]
