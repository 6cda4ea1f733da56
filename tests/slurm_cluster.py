"""A single-node Slurm cluster on this machine, for tests/test_slurm.py and by hand.

    python tests/slurm_cluster.py start DIR     # writes DIR/slurm.conf, starts munged, slurmctld, slurmd
    SLURM_CONF=DIR/slurm.conf sinfo              # use it
    python tests/slurm_cluster.py stop DIR      # stops what start started

Debian's packages (``apt-get install slurmctld slurmd slurm-client munge``; :func:`ensure_installed`
does it when run as root). The cluster is one node (this host, all its CPUs), one partition
``debug``, no accounting (so ``sacct`` warns; submitit falls back to ``squeue``), process tracking
without cgroups, and every file under DIR. Nothing here is needed to use quadnn on a real cluster.
"""

from __future__ import annotations

import os
import shutil
import signal
import socket
import subprocess
import sys
import time
from pathlib import Path

DAEMONS = ("slurmctld", "slurmd", "munged")


def ensure_installed() -> bool:
    """True if the Slurm daemons and munge are here, installing Debian's packages if root may."""
    if all(shutil.which(d) for d in DAEMONS) and shutil.which("sbatch"):
        return True
    if os.geteuid() != 0 or not shutil.which("apt-get"):
        return False
    env = {**os.environ, "DEBIAN_FRONTEND": "noninteractive"}
    pkgs = ["slurmctld", "slurmd", "slurm-client", "munge"]
    for cmd in (["apt-get", "update", "-qq"], ["apt-get", "install", "-y", "-qq", "--no-install-recommends", *pkgs]):
        if subprocess.run(cmd, env=env, capture_output=True, timeout=600).returncode != 0:
            return False
    return all(shutil.which(d) for d in DAEMONS)


def _conf(d: Path) -> str:
    host = socket.gethostname()
    mem_mb = os.sysconf("SC_PAGE_SIZE") * os.sysconf("SC_PHYS_PAGES") // 2**20
    return "\n".join([
        "ClusterName=quadnn", f"SlurmctldHost={host}", "SlurmUser=root", "SlurmdUser=root",
        "AuthType=auth/munge", f"AuthInfo=socket={d / 'munge.socket'}",
        f"StateSaveLocation={d / 'state'}", f"SlurmdSpoolDir={d / 'spool'}",
        f"SlurmctldPidFile={d / 'slurmctld.pid'}", f"SlurmdPidFile={d / 'slurmd.pid'}",
        f"SlurmctldLogFile={d / 'slurmctld.log'}", f"SlurmdLogFile={d / 'slurmd.log'}",
        "ProctrackType=proctrack/linuxproc", "TaskPlugin=task/none", "ReturnToService=2",
        "SchedulerType=sched/backfill", "SelectType=select/cons_tres", "SelectTypeParameters=CR_Core_Memory",
        "JobAcctGatherType=jobacct_gather/none", "AccountingStorageType=accounting_storage/none",
        "MpiDefault=none", "MinJobAge=3600", "SlurmctldTimeout=30", "SlurmdTimeout=30",
        f"NodeName={host} CPUs={os.cpu_count()} RealMemory={int(mem_mb * 0.8)} State=UNKNOWN",
        "PartitionName=debug Nodes=ALL Default=YES MaxTime=INFINITE State=UP", "",
    ])  # fmt: skip


def start(d: Path, timeout: float = 60.0) -> dict[str, str]:
    """Start munged, slurmctld and slurmd with everything under ``d``; the environment for clients."""
    d.mkdir(parents=True, exist_ok=True)
    for sub in ("state", "spool"):
        (d / sub).mkdir(exist_ok=True)
    conf = d / "slurm.conf"
    conf.write_text(_conf(d))
    key = d / "munge.key"
    key.write_bytes(os.urandom(1024))
    key.chmod(0o400)
    files = {"key-file": key, "socket": d / "munge.socket", "pid-file": d / "munged.pid",
             "log-file": d / "munged.log", "seed-file": d / "munged.seed"}  # fmt: skip
    munge = ["munged", "--force", *(f"--{k}={v}" for k, v in files.items())]
    subprocess.run(munge, check=True, capture_output=True, timeout=30)
    env = {**os.environ, "SLURM_CONF": str(conf)}
    subprocess.run(["slurmctld", "-f", str(conf)], check=True, env=env, capture_output=True, timeout=30)
    subprocess.run(["slurmd", "-f", str(conf)], check=True, env=env, capture_output=True, timeout=30)
    t0 = time.monotonic()
    while time.monotonic() - t0 < timeout:  # until the node takes jobs
        r = subprocess.run(["sinfo", "-h", "-o", "%T"], env=env, capture_output=True, text=True)
        if r.returncode == 0 and r.stdout.strip() in ("idle", "mixed"):
            return {"SLURM_CONF": str(conf)}
        time.sleep(0.5)
    raise RuntimeError(f"the Slurm node did not come up in {timeout:g} s: {(d / 'slurmctld.log').read_text()[-2000:]}")


def stop(d: Path) -> None:
    """Stop the daemons :func:`start` started (by their pid files)."""
    for name in ("slurmd", "slurmctld", "munged"):
        pid_file = d / f"{name}.pid"
        if pid_file.exists():
            try:
                os.kill(int(pid_file.read_text().split()[0]), signal.SIGTERM)
            except (ProcessLookupError, ValueError):
                pass
    time.sleep(0.5)


if __name__ == "__main__":
    what, where = sys.argv[1], Path(sys.argv[2])
    if what == "start":
        if not ensure_installed():
            sys.exit("Slurm or munge is not installed (apt-get install slurmctld slurmd slurm-client munge)")
        print(f"export SLURM_CONF={start(where)['SLURM_CONF']}")
    else:
        stop(where)
