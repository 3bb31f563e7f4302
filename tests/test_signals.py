"""A signal ends a run with one line and its conventional exit status (issue 44).

SIGTERM sent to a run's process group (``timeout -s TERM``, a scheduler) killed SUMO's
process as it interrupted the run, and closing the env then raised "the SUMO process
died" as a traceback with exit status 1, where Ctrl-C gave "tscobs: interrupted".
"""

from __future__ import annotations

import os
import signal
import sys
import time
from pathlib import Path

import pytest

from tscobs.envs.tsc.generate import generate
from tscobs.envs.tsc.network import custom
from tscobs.envs.tsc.traffic_env import TrafficSignalEnv
from tscobs.interrupts import INTERRUPTED, sigterm_as_interrupt

pytestmark = pytest.mark.skipif(sys.platform == "win32", reason="POSIX signals")


def test_a_sigterm_ends_the_block_with_one_line_and_status_143(capsys):
    with pytest.raises(SystemExit) as ended, sigterm_as_interrupt():
        try:
            os.kill(os.getpid(), signal.SIGTERM)
            signal.sigtimedwait([], 0)  # let the handler run here
            raise AssertionError("SIGTERM did not interrupt")
        finally:
            # What a clean-up meets after the signal (SUMO killed with the group).
            raise RuntimeError("the SUMO process died during 'close'")
    assert ended.value.code == 143
    assert capsys.readouterr().err == INTERRUPTED + "\n"
    assert signal.getsignal(signal.SIGTERM) is signal.SIG_DFL


def test_ctrl_c_is_still_a_keyboard_interrupt(capsys):
    with pytest.raises(KeyboardInterrupt), sigterm_as_interrupt():
        os.kill(os.getpid(), signal.SIGINT)
        signal.sigtimedwait([], 0)
    assert capsys.readouterr().err == ""


@pytest.mark.sumo
def test_an_env_whose_sumo_process_died_still_closes(tmp_path):
    made = generate("grid", tmp_path, size=2, end=300, demand=900)
    env = TrafficSignalEnv(custom(made.net, made.routes, end_time=300))
    env.reset(seed=0)
    # SIGTERM to the group reaches the libsumo worker and its simulation's process.
    process = env._conn._process
    simulation = env._conn.pid
    os.kill(simulation, signal.SIGTERM)
    process.send_signal(signal.SIGTERM)
    process.wait()
    for _ in range(200):  # the simulation's process, reaped by init once it is gone
        if not Path(f"/proc/{simulation}").exists():
            break
        time.sleep(0.05)
    env.close()  # raised SumoWorkerError("the SUMO process died ...")
    assert env._worker is None and env._tmp is None
