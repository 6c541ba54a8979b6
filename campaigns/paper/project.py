#!/usr/bin/env python3
"""The paper scpack campaign (alpha 10-40, N 3072-6144, backend cuda; see init.py): a signac-flow FlowProject (see campaigns/README.md).

    python project.py status -d            # every job, its labels (done, failed) and eligible operations
    python project.py run [-n N] [--parallel P] [--retry-failed]
    python project.py failed               # failed or unconverged jobs: status, exit code, message
    python project.py submit -n N          # a cluster job script (SLURM on a SLURM host; --pretend shows it)

Operation jam (per job): writes sc_jam.json into the job folder and runs sc_jam --protocol
bulk,shear into packing.h5; done when packing.h5's /run status is converged. The outcome is in
the job document (jam.status, jam.message, jam.exit_code, jam.wall_seconds); a job that did
not converge is flagged (jam_failed) and not retried unless --retry-failed.
"""

import os
import sys
from pathlib import Path

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE.parent))

from flow import FlowProject  # noqa: E402

import scpack_flow  # noqa: E402


class Paper(FlowProject):
    pass


jam = scpack_flow.define_operations(Paper)

if __name__ == "__main__":
    scpack_flow.main(Paper, os.environ.get("SCPACK_CAMPAIGN_ROOT", HERE))
