#!/usr/bin/env bash
# Hostile inputs that do not fit bad_configs.txt's one-line table (issue 28, items 5, 7, 9,
# 12): deep JSON, config files that are not regular files or too large, command-line values,
# names too long for the directory, and the temporary files a SIGKILL leaves behind. Each
# refusal: exit 2, one line naming the field or file, no file written. Seconds in all.
#   hostile_inputs.sh SC_JAM WORKDIR
set -u
sc_jam=$1 work=$2
rm -rf "$work" && mkdir -p "$work" && cd "$work" || exit 1
fails=0 count=0
small='"scene":{"n":128,"alpha":2,"large_fraction":0,"phi":0.75}'

# refused EXPECT ARGS...: exit 2 within 20 s, one line holding EXPECT, no file left in out/
refused() {
  local expect=$1; shift
  count=$((count + 1))
  rm -rf out && mkdir out
  timeout 20 "$sc_jam" "$@" > out.txt 2> err.txt
  local rc=$? msg lines
  msg=$(cat err.txt); lines=$(wc -l < err.txt)
  local what="$*"; what=${what:0:100}
  if [[ $rc -ne 2 ]]; then echo "FAIL [$what]: exit code $rc, expected 2 (${msg:0:300})"; fails=$((fails + 1))
  elif [[ "$msg" != *"$expect"* ]]; then echo "FAIL [$what]: message '${msg:0:300}' lacks '$expect'"; fails=$((fails + 1))
  elif [[ $lines -ne 1 ]]; then echo "FAIL [$what]: message is $lines lines"; fails=$((fails + 1))
  elif [[ -n "$(ls -A out)" ]]; then echo "FAIL [$what]: files written: $(ls -A out)"; fails=$((fails + 1))
  else echo "ok   [$what] -> ${msg:0:200}"; fi
}

# item 5: deep JSON, refused before parsing (70,000 levels was a SIGSEGV), inside a string not
python3 -c "print('[' * 70000 + ']' * 70000)" > deep.json
refused "nested more than 64 levels" deep.json -o out/p.h5
python3 -c "print('{\"_doc\":' + '{\"a\":' * 10000 + '1' + '}' * 10000 + '}')" > deep_doc.json
refused "nested more than 64 levels" deep_doc.json -o out/p.h5
# a _doc 60 levels deep is accepted, and stored once: the file's /config/given is the config
# in one line (indented, it grew with the square of the depth: 7,000 bytes here, 5 GB at 50,000)
python3 -c "print('{\"_doc\":' + '{\"x\":' * 60 + '\"[{\"' + '}' * 60 + ',$small}')" > doc60.json
count=$((count + 1))
"$sc_jam" doc60.json -o doc60.h5 --max-steps 10 --quiet --threads 1; rc=$?
given=$(h5dump -d /config/given doc60.h5 2>/dev/null | wc -c); limit=$(( 2 * $(wc -c < doc60.json) + 400 ))
if [[ $rc -ne 3 ]]; then echo "FAIL [doc60]: exit code $rc, expected 3 (written, not converged)"; fails=$((fails + 1))
elif [[ $given -gt $limit ]]; then echo "FAIL [doc60]: /config/given dumps as $given bytes (more than $limit)"; fails=$((fails + 1))
else echo "ok   [doc60] -> /config/given dumps as $given bytes"; fi

# item 9: config files that are not regular files, or too large, refused before reading
refused "/dev/zero: the config is a character device, not a regular file" /dev/zero -o out/p.h5
mkfifo fifo.json
refused "fifo.json: the config is a FIFO, not a regular file" fifo.json -o out/p.h5
ln -s loop_b.json loop_a.json && ln -s loop_a.json loop_b.json
refused "loop_a.json: cannot read the config file: a loop of symbolic links" loop_a.json -o out/p.h5
python3 -c "print('{}' + ' ' * 5000000)" > big.json
refused "big.json: the config file is 5000003 bytes, more than the 4194304" big.json -o out/p.h5

# item 12: -o "" as output.path = "" is; --max-steps beyond a long long (CLI11 clamped it)
printf '{%s}' "$small" > small.json
( cd out && timeout 20 "$sc_jam" ../small.json -o "" --quiet 2> ../err.txt; echo $? > ../rc.txt )
count=$((count + 1))
if [[ $(cat rc.txt) -ne 2 || -n "$(ls -A out)" ]] || ! grep -q -- '--output = "": must not be empty' err.txt; then
  echo "FAIL [-o \"\"]: exit $(cat rc.txt), $(cat err.txt), files: $(ls -A out)"; fails=$((fails + 1))
else echo "ok   [-o \"\"] -> $(cat err.txt)"; fi
refused "--max-steps = 99999999999999999999: out of range" small.json --max-steps 99999999999999999999 -o out/p.h5
refused '--max-steps = "10x": must be an integer' small.json --max-steps 10x -o out/p.h5
# a name too long for the directory (NAME_MAX), or whose temporary name .NAME.tmp.PID is:
# refused before the run (the jam was lost at the write)
long300=out/$(printf 'x%.0s' {1..300}).h5 long250=out/$(printf 'y%.0s' {1..250}).h5
refused "output.path" small.json -o "$long300"
refused "more than the 255 a name may have here (NAME_MAX)" small.json -o "$long250"
refused "checkpoint.path" small.json -o out/$(printf 'z%.0s' {1..238}).h5 # its .ckpt's temporary name

# item 12: temporary files of writes killed (SIGKILL) before their rename: a dead process's is
# removed by the next run that writes the name; a live process's, a folder and another
# name's are left
sh -c 'exit 0' & dead=$!; wait $dead
mkdir stale && echo partial > stale/.s.h5.tmp.$dead && echo live > stale/.s.h5.tmp.$$ &&
  mkdir stale/.s.h5.tmp.999999999 && echo other > stale/.t.h5.tmp.$dead
count=$((count + 1))
"$sc_jam" small.json -o stale/s.h5 --max-steps 10 --quiet --threads 1; rc=$?
left=$(cd stale && ls -A | sort | tr '\n' ' ')
if [[ $rc -ne 3 || "$left" != ".s.h5.tmp.$$ .s.h5.tmp.999999999 .t.h5.tmp.$dead s.h5 " ]]; then
  echo "FAIL [stale temporaries]: exit $rc, left: $left"; fails=$((fails + 1))
else echo "ok   [stale temporaries] -> left: $left"; fi

echo "$count cases, $fails failures"
[[ $fails -eq 0 ]]
