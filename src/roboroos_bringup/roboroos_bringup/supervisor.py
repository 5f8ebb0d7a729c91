"""Keeps the match's node processes running: start, restart the ones that die, stop them all.

No ROS here: processes are started with roboroos_common.launching, which gives each its own
process group so stopping a node stops everything it spawned. Every start, exit and restart is
logged, a restarted node's output is appended to its log (the crash that caused the restart stays
readable), and processes.json in the output folder always lists the live pids (tests use it to
kill a node on purpose). A node that exits within quick_failure_s of its start
max_quick_failures times in a row is not restarted again: it cannot stay up (a bad parameter, a
missing library), and `failure` says which and why, so the match ends as failed instead of
playing on without it in a restart loop. Stopping stops every node at once and then removes the
shared hardware blocks a killed simulator left in /dev/shm; remove_dds_leftovers() the Fast DDS
shared-memory files no process uses any more (roboroos_common.dds_shm: killed participants
leave theirs).
"""
import json
import logging
import os
import time
from dataclasses import dataclass
from pathlib import Path

import psutil

from roboroos_bringup.match_config import NodeSpec
from roboroos_common import dds_shm, hardware_interface
from roboroos_common.launching import NodeProcess, start_node, stop_processes

LOG = logging.getLogger('roboroos.supervisor')
CPU_SAMPLE_PERIOD_S = 2.0   # reading /proc for a dozen processes is not free: not every poll
# a Fast DDS file this young may belong to a participant that has created it and not mapped it yet
DDS_FILE_MIN_AGE_S = 1.0
# Fast DDS lets go of the peers' segments some time after rclpy's shutdown (dds_shm.released_by)
DDS_RELEASE_TIMEOUT_S = 5.0


@dataclass
class _Running:
    spec: NodeSpec
    process: NodeProcess
    restarts: int = 0
    cpu_s_before_restarts: float = 0.0   # CPU of the earlier incarnations of this node
    last_cpu_s: float = 0.0              # latest reading of the current one (lost once it exits)
    psutil_process: psutil.Process | None = None
    restart_at: float | None = None      # monotonic time of a pending restart
    quick_failures: int = 0              # consecutive exits soon after a start: backs off
    given_up: str | None = None          # why it is not restarted any more

    def total_cpu_s(self) -> float:
        return self.cpu_s_before_restarts + self.last_cpu_s


class Supervisor:
    """Starts NodeSpecs on one ROS domain and restarts the ones that exit while supervising."""

    def __init__(self, specs: list[NodeSpec], domain_id: int, out_dir: Path,
                 restart_delay_s: float = 0.5, max_restart_delay_s: float = 10.0,
                 quick_failure_s: float = 5.0, max_quick_failures: int = 5,
                 shm_dir: str = '/dev/shm'):
        self.specs = specs
        self.domain_id = domain_id
        self.out_dir = out_dir
        self.log_dir = out_dir / 'logs'
        self.restart_delay_s = restart_delay_s
        self.max_restart_delay_s = max_restart_delay_s
        self.quick_failure_s = quick_failure_s
        self.max_quick_failures = max_quick_failures
        self.shm_dir = shm_dir
        self.running: dict[str, _Running] = {}
        self.events: list[str] = []
        self._started_at = time.monotonic()
        self._next_cpu_sample_s = 0.0

    def _launch(self, spec: NodeSpec, restart: int = 0) -> NodeProcess:
        return start_node(spec.package, spec.executable, self.domain_id, self.log_dir,
                          name=spec.name, namespace=spec.namespace, params=spec.params,
                          restart=restart)

    def start_all(self) -> None:
        for spec in self.specs:
            process = self._launch(spec)
            self.running[spec.key] = _Running(spec, process, psutil_process=_psutil(process.pid))
            LOG.info('started %s (pid %d): %s %s', spec.key, process.pid, spec.package,
                     spec.executable)
        self._write_pids()

    def poll(self) -> list[str]:
        """Restart nodes that have exited (after a delay that doubles while they keep failing
        right after starting); returns the keys restarted in this call."""
        restarted = []
        now = time.monotonic()
        sample_cpu = now >= self._next_cpu_sample_s
        if sample_cpu:
            self._next_cpu_sample_s = now + CPU_SAMPLE_PERIOD_S
        for key, entry in self.running.items():
            if entry.process.alive():
                if sample_cpu:
                    entry.last_cpu_s = _cpu_seconds(entry.psutil_process) or entry.last_cpu_s
                continue
            if entry.given_up is not None:
                continue
            if entry.restart_at is None:
                self._schedule_restart(key, entry, now)
            elif now >= entry.restart_at:
                entry.restart_at = None
                entry.restarts += 1
                entry.process = self._launch(entry.spec, restart=entry.restarts)
                entry.psutil_process = _psutil(entry.process.pid)
                restarted.append(key)
        if restarted:
            self._write_pids()
        return restarted

    def started_at(self, key: str) -> float | None:
        """When (monotonic s) the running process of key started; None: no such node, or it is
        not running."""
        entry = self.running.get(key)
        if entry is None or not entry.process.alive():
            return None
        return entry.process.started_at

    def kill(self, key: str, reason: str) -> None:
        """SIGKILL a node that runs but does not work (hang_watch.py); poll() then restarts it
        as after any exit."""
        message = f'{key} {reason}: killed to be restarted'
        LOG.warning(message)
        self.events.append(f'{time.monotonic() - self._started_at:.1f} s: {message}')
        self.running[key].process.kill()

    def _schedule_restart(self, key: str, entry: _Running, now: float) -> None:
        code = entry.process.popen.returncode
        lived_s = now - entry.process.started_at
        entry.cpu_s_before_restarts += entry.last_cpu_s
        entry.last_cpu_s = 0.0
        entry.process.stop()
        entry.quick_failures = entry.quick_failures + 1 if lived_s < self.quick_failure_s else 0
        if entry.quick_failures >= self.max_quick_failures:
            entry.given_up = (f'{key} exited {entry.quick_failures} times in a row within '
                              f'{self.quick_failure_s:.0f} s of starting (last exit code {code}): '
                              f'not restarted again; see {entry.process.log_path}')
            LOG.error(entry.given_up)
            self.events.append(f'{now - self._started_at:.1f} s: {entry.given_up}')
            return
        delay_s = min(self.max_restart_delay_s,
                      self.restart_delay_s * 2 ** max(0, entry.quick_failures - 1))
        entry.restart_at = now + delay_s
        message = (f'{key} exited with code {code} after {lived_s:.1f} s: restarting in '
                   f'{delay_s:.1f} s (restart #{entry.restarts + 1})')
        LOG.warning(message)
        self.events.append(f'{now - self._started_at:.1f} s: {message}')

    @property
    def failure(self) -> str | None:
        """Why the match cannot go on: the nodes that could not stay up (None: all can)."""
        reasons = [entry.given_up for entry in self.running.values() if entry.given_up]
        return '; '.join(reasons) if reasons else None

    def cpu_percent(self) -> dict[str, float]:
        """Each node's CPU use since the match started, in % of one core."""
        elapsed = max(time.monotonic() - self._started_at, 1e-6)
        for entry in self.running.values():
            if entry.process.alive():
                entry.last_cpu_s = _cpu_seconds(entry.psutil_process) or entry.last_cpu_s
        return {key: 100.0 * entry.total_cpu_s() / elapsed for key, entry in self.running.items()}

    def restarts(self) -> dict[str, int]:
        return {key: entry.restarts for key, entry in self.running.items()}

    def stop_all(self, timeout_s: float = 5.0) -> dict[str, float]:
        """Stop every node at once (SIGINT, then harder: launching.stop_processes) and remove the
        hardware blocks a killed simulator left behind; returns the final CPU % per node."""
        cpu = self.cpu_percent()
        entries = list(self.running.items())
        codes = stop_processes([entry.process for _, entry in entries], timeout_s)
        for (key, _), code in zip(entries, codes, strict=True):
            LOG.info('stopped %s (exit code %s)', key, code)
        self._write_pids()
        for path in self._leftover_blocks():
            path.unlink(missing_ok=True)
            LOG.warning('removed %s, left by a simulator that did not stop cleanly', path)
        return cpu

    def remove_dds_leftovers(self) -> int:
        """Remove the Fast DDS shared-memory files no process uses any more (killed nodes leave
        theirs); call it once every participant of the match is gone, the match's own monitor
        too: a live participant keeps the queues of the peers it talked to mapped, and a shut
        down one keeps them a moment longer, so this waits until this process maps none."""
        if not dds_shm.released_by(os.getpid(), DDS_RELEASE_TIMEOUT_S, self.shm_dir):
            LOG.warning('this process still maps Fast DDS files %.0f s after its participant was '
                        'shut down: those are left', DDS_RELEASE_TIMEOUT_S)
        removed = dds_shm.remove_stale_files(self.shm_dir, min_age_s=DDS_FILE_MIN_AGE_S)
        if removed:
            LOG.info('removed %d Fast DDS shared-memory files no process uses (left by killed '
                     'participants)', len(removed))
        return len(removed)

    def _leftover_blocks(self) -> list[Path]:
        """The /dev/shm blocks of this match's run ids (a node's empty hw_run_id means its ROS
        domain, as in the nodes themselves)."""
        run_ids = {str(spec.params.get('hw_run_id') or self.domain_id) for spec in self.specs}
        return [path for run_id in sorted(run_ids)
                for path in hardware_interface.run_blocks(run_id, self.shm_dir)]

    def _write_pids(self) -> None:
        table = {key: {'pid': entry.process.pid, 'alive': entry.process.alive(),
                       'restarts': entry.restarts, 'log': str(entry.process.log_path)}
                 for key, entry in self.running.items()}
        path = self.out_dir / 'processes.json'
        path.write_text(json.dumps(table, indent=2))


def _psutil(pid: int) -> psutil.Process | None:
    try:
        return psutil.Process(pid)
    except psutil.NoSuchProcess:
        return None


def _cpu_seconds(process: psutil.Process | None) -> float:
    """User + system CPU seconds of a node process (0 once it is gone; nodes spawn no children)."""
    if process is None:
        return 0.0
    try:
        times = process.cpu_times()
        return times.user + times.system
    except psutil.NoSuchProcess:
        return 0.0
