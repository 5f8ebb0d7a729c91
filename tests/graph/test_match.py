"""A short match of the whole graph, run the way users run it (scripts/match.py), with one robot
node killed on purpose during play: the supervisor must bring it back and the robot must move again.
One match serves all the tests of this module (it is the most expensive thing CI does)."""
import json
import math
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest
import rclpy

from roboroos_bringup.recording import read_recording
from roboroos_common import field, stamps
from roboroos_common.vocabulary import Team
from roboroos_msgs.msg import RefereeState, RobotStatus

pytestmark = pytest.mark.graph
REPO = Path(__file__).resolve().parents[2]
PLAY_S = 25.0
KILLED = 'robot_2'
EXPECTED_TRUTH_READERS = {'/camera', '/referee', '/opponents'}
ALLOWED_TRUTH_READERS = EXPECTED_TRUTH_READERS | {'/match_monitor'}
KILLED_ID = 2


class MatchRun:
    def __init__(self, out: Path, result: subprocess.CompletedProcess, killed_at_s: float | None,
                 truth_subscribers: set[str]):
        self.out = out
        self.result = result
        self.killed_at_s = killed_at_s
        self.truth_subscribers = truth_subscribers
        self.recording = read_recording(out / 'match.mcap')


def ground_truth_subscribers(domain_id: int) -> set[str]:
    """Fully qualified names of the nodes subscribed to /sim/ground_truth on the live graph."""
    context = rclpy.context.Context()
    rclpy.init(context=context, domain_id=domain_id)
    node = rclpy.create_node('ground_truth_auditor', context=context)
    try:
        # Discovery trickles in, and an endpoint can show up before its node's name does: ask
        # until the expected readers are all seen and an answer names every subscriber.
        deadline = time.monotonic() + 20.0
        names = set()
        while time.monotonic() < deadline:
            time.sleep(0.5)
            infos = node.get_subscriptions_info_by_topic('/sim/ground_truth')
            answer = {(i.node_namespace.rstrip('/') + '/' + i.node_name) for i in infos}
            names |= {n for n in answer if '_UNKNOWN_' not in n}
            if EXPECTED_TRUTH_READERS <= names and not any('_UNKNOWN_' in n for n in answer):
                return names
        return names | {n for n in answer if '_UNKNOWN_' in n}
    finally:
        node.destroy_node()
        rclpy.try_shutdown(context=context)


@pytest.fixture(scope='module')
def match(tmp_path_factory, allocate_domain_id):
    out = tmp_path_factory.mktemp('match')
    domain_id = allocate_domain_id()
    argv = [sys.executable, str(REPO / 'scripts' / 'match.py'), '--out', str(out),
            '--domain-id', str(domain_id), '--halves', '1',
            '--half-length-s', str(PLAY_S), '--opponents', 'wander', '--seed', '3',
            '--wall-limit-s', '150']
    console = out / 'console.txt'   # a file, not a pipe: a full pipe would stall the match
    with console.open('w') as console_file:
        process = subprocess.Popen(argv, stdout=console_file, stderr=subprocess.STDOUT,
                                   cwd=REPO, start_new_session=True)
    killed_at_s = None
    truth_subscribers = set()
    deadline = time.monotonic() + 240
    try:
        while process.poll() is None and time.monotonic() < deadline:
            time.sleep(1.0)
            log = (out / 'match.log').read_text() if (out / 'match.log').exists() else ''
            if killed_at_s is None and log.count(' PLAY ') >= 8:   # ~8 s into play
                truth_subscribers = ground_truth_subscribers(domain_id)
                pid = json.loads((out / 'processes.json').read_text())[KILLED]['pid']
                os.kill(pid, signal.SIGKILL)
                killed_at_s = time.time()
    finally:
        # SIGINT lets the match stop its nodes (they run in sessions of their own, out of reach
        # of a signal to the match's group); SIGKILL only if it does not manage that in time
        if process.poll() is None:
            os.killpg(process.pid, signal.SIGINT)
        try:
            process.wait(timeout=60)
        except subprocess.TimeoutExpired:
            os.killpg(process.pid, signal.SIGKILL)
            process.wait()
    return MatchRun(out, subprocess.CompletedProcess(argv, process.returncode,
                                                     console.read_text(), ''),
                    killed_at_s, truth_subscribers)


def truth_frames(run: MatchRun):
    return [m for _, m in run.recording['/sim/ground_truth']]


def test_match_runs_to_full_time_and_leaves_its_files(match):
    assert match.result.returncode == 0, match.result.stdout[-3000:]
    assert 'full time' in match.result.stdout
    for name in ('match.mcap', 'summary.md', 'summary.json', 'score.txt', 'trails.png',
                 'flood_fill.png', 'camera.mp4', 'processes.json'):
        assert (match.out / name).stat().st_size > 0, name


def test_score_and_summary_agree_with_the_referee(match):
    final = [m for _, m in match.recording['/referee/state']][-1]
    assert final.stage == RefereeState.STAGE_FULL_TIME
    summary = json.loads((match.out / 'summary.json').read_text())
    assert (summary['score_ours'], summary['score_theirs']) == (final.score_ours,
                                                                final.score_theirs)
    assert (match.out / 'score.txt').read_text().split() == [str(final.score_ours),
                                                             str(final.score_theirs)]
    assert f'| final score (ours : theirs) | {final.score_ours} : {final.score_theirs} |' in \
        (match.out / 'summary.md').read_text()


def test_the_ball_moves(match):
    balls = [(f.ball.x, f.ball.y) for f in truth_frames(match)]
    travelled = sum(math.dist(a, b) for a, b in zip(balls, balls[1:], strict=False))
    assert travelled > 0.5, f'the ball travelled only {travelled:.2f} m'


def test_robots_reach_their_goto_targets(match):
    """Some robot stands in the cell MAPS told it to go to, as the ground truth shows it."""
    truth = truth_frames(match)
    times = [stamps.to_s(f.header.stamp) for f in truth]
    reached = set()
    for robot_id in range(1, 5):
        for _, status in match.recording.get(f'/robot_{robot_id}/status', []):
            if status.mode != RobotStatus.MODE_NAVIGATE or status.target_cell_x < 0:
                continue
            status_s = stamps.to_s(status.header.stamp)
            index = min(range(len(times)), key=lambda i: abs(times[i] - status_s))
            robot = next(r for r in truth[index].robots if r.team == Team.OURS and r.id == robot_id)
            if not field.in_field(robot.x, robot.y):
                continue
            cell = field.world_to_cell(robot.x, robot.y)
            if (cell.col, cell.row) == (status.target_cell_x, status.target_cell_y):
                reached.add(robot_id)
                break
    assert len(reached) >= 2, f'robots that reached a GOTO target: {sorted(reached)}'


def test_a_killed_robot_node_is_restarted_and_moves_again(match):
    assert match.killed_at_s is not None, 'play never went on long enough to kill a robot'
    assert f'{KILLED} exited with code -9' in match.result.stdout
    processes = json.loads((match.out / 'processes.json').read_text())
    assert processes[KILLED]['restarts'] == 1
    statuses = [s for _, s in match.recording[f'/robot_{KILLED_ID}/status']]
    assert any(stamps.to_s(s.header.stamp) > match.killed_at_s + 1.0 for s in statuses), \
        'the restarted robot never published its status'
    after = [(f.header, next(r for r in f.robots if r.team == Team.OURS and r.id == KILLED_ID))
             for f in truth_frames(match) if stamps.to_s(f.header.stamp) > match.killed_at_s + 3.0]
    positions = [(r.x, r.y) for _, r in after]
    moved = max(math.dist(positions[0], p) for p in positions)
    assert moved > 0.05, f'robot {KILLED_ID} moved only {moved:.3f} m after its restart'


def test_the_recording_holds_every_main_topic(match):
    for topic in ('/referee/state', '/vision/frame', '/maps/commands', '/sim/ground_truth',
                  '/robot_1/rf/packet', '/robot_1/status', '/robot_1/grid'):
        assert len(match.recording.get(topic, [])) > 10, topic


def test_no_team_node_reads_the_ground_truth(match):
    """Vision, MAPS, RF and the robots must not cheat (docs/architecture.md): only the camera,
    the referee, the opponents and the match recorder may subscribe to /sim/ground_truth."""
    assert EXPECTED_TRUTH_READERS <= match.truth_subscribers
    assert match.truth_subscribers <= ALLOWED_TRUTH_READERS


def test_every_delivered_packet_is_decided_on(match):
    """Between two of a robot's statuses it accepted every packet rf_node delivered to it (the
    recording has them): no packet is overwritten in the robot's subscription when two arrive
    together (robot_node.PACKET_QOS; before it, a robot missed 3 % of them). The window is cut
    by stamps, the packets' sent and the statuses' published, so the packets in flight at each
    end differ: a clean CI run counted 829 accepted of 835 (robot 3), so up to 1 % (2 at
    least) may straddle the ends."""
    for robot_id in (1, 3, 4):                       # robot 2 is killed on purpose
        statuses = [s for _, s in match.recording[f'/robot_{robot_id}/status']]
        first, last = statuses[len(statuses) // 4], statuses[-2]
        start_s, end_s = stamps.to_s(first.header.stamp), stamps.to_s(last.header.stamp)
        delivered = sum(1 for _, p in match.recording[f'/robot_{robot_id}/rf/packet']
                        if start_s < stamps.to_s(p.header.stamp) <= end_s)
        accepted = ((last.packets_received - last.packets_rejected)
                    - (first.packets_received - first.packets_rejected))
        assert delivered > 100, (robot_id, delivered)
        assert abs(accepted - delivered) <= max(2, round(0.01 * delivered)), (
            robot_id, accepted, delivered)
