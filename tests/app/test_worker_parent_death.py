"""Workers die with their parent: a SIGKILLed parent leaves no pool worker computing."""

import os
import signal
import subprocess
import sys
import time

#: The parent: a 2-worker local pool running long cases; it prints the workers' pids.
PARENT = """
import os, sys, time
from aeroelastic.executor import local_pool

def sleeper(seconds):
    time.sleep(seconds)
    return os.getpid()

if __name__ == "__main__":
    with local_pool(2) as pool:
        pids = {pool.submit(os.getpid).result() for _ in range(8)}
        futures = [pool.submit(sleeper, 60) for _ in range(2)]
        print(" ".join(map(str, sorted(pids))), flush=True)
        time.sleep(60)
"""


def _alive(pid):
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    with open(f"/proc/{pid}/stat") as f:  # a zombie is dead, only not yet reaped
        return f.read().split(")")[-1].split()[0] != "Z"


def test_pool_workers_exit_promptly_after_their_parent_is_killed(tmp_path):
    script = tmp_path / "parent.py"
    script.write_text(PARENT)
    parent = subprocess.Popen([sys.executable, str(script)], stdout=subprocess.PIPE, text=True)
    workers = [int(pid) for pid in parent.stdout.readline().split()]
    assert len(workers) >= 1 and all(_alive(pid) for pid in workers)
    parent.send_signal(signal.SIGKILL)
    parent.wait()
    deadline = time.monotonic() + 10.0  # the watch polls every 0.5 s; 10 s for a loaded CI
    while any(_alive(pid) for pid in workers) and time.monotonic() < deadline:
        time.sleep(0.1)
    assert not any(_alive(pid) for pid in workers), "orphan workers still running"
