"""The Python reader of the bad-input table (tests/tools/hostile_files.sh): every hostile file
whose readers include p given to `scpack info FILE` (scpack.cli.main, which calls scpack.load),
in this one process (a Python start per file would cost ~0.5 s each). For each it writes
OUT/ID.rc (the exit code main returns; 1 for an exception main lets through, with its
traceback as the line, so that the table shows it) and OUT/ID.err (what it printed on stderr).

    hostile_python.py CASES_TSV FILES_DIR OUT_DIR
"""

import contextlib
import io
import os
import sys
import traceback

cases, files, out = sys.argv[1:4]
os.makedirs(out, exist_ok=True)

from scpack import cli  # noqa: E402

n = 0
with open(cases) as f:
    for row in f:
        case_id, readers = row.rstrip("\n").split("\t")[:2]
        if "p" not in readers:
            continue
        err, sink = io.StringIO(), io.StringIO()
        with contextlib.redirect_stderr(err), contextlib.redirect_stdout(sink):
            try:
                rc = cli.main(["info", os.path.join(files, case_id + ".h5")])
            except SystemExit as e:  # argparse
                rc = e.code if isinstance(e.code, int) else 1
            except BaseException:  # noqa: BLE001 a crash of the reader: recorded, not raised
                rc = 1
                print(traceback.format_exc().strip().splitlines()[-1], file=sys.stderr)
        with open(os.path.join(out, case_id + ".rc"), "w") as g:
            g.write(f"{rc}\n")
        with open(os.path.join(out, case_id + ".err"), "w") as g:
            g.write(err.getvalue())
        n += 1
print(f"hostile_python: {n} files read")
