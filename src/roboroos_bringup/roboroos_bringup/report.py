"""What a match leaves behind: summary, trail plots, the flood-fill grid and the video's highlight.

Everything except CPU use and restarts is computed from the MCAP recording, read back with the
mcap_ros2 decoder (recording.py), so a report that exists proves the recording reads back. The
arena has every message it recorded in hand: its report is computed from those, and the MCAP's
own index must then count the same messages per topic (recording.verified), which proves
the file complete without decoding it again (1.7 s of a 2 x 60 s match).
"""
import json
from dataclasses import asdict
from pathlib import Path

from roboroos_bringup.match_metrics import MatchSummary, summarise
from roboroos_bringup.plots import plot_flood_fill, plot_trails
from roboroos_bringup.recording import collector_paused, read_recording, verified
from roboroos_bringup.summary import format_table
from roboroos_bringup.video import write_highlight_gif

HIGHLIGHT_NAME = 'goal_highlight.gif'


def write_report(out_dir: Path, recording_path: Path, robot_count: int, cpu: dict,
                 restarts: dict, events: list, video_path: Path | None,
                 highlight_at_s: float | None, camera_images: int, title: str,
                 failure: str | None = None, extra: dict | None = None,
                 messages: dict | None = None) -> MatchSummary:
    """Write summary.json/md, score.txt, trails.png, flood_fill.png and, when the match had a
    goal, goal_highlight.gif to out_dir.

    video_path: the match's MP4 (closed), None or a missing file when it has none.
    highlight_at_s: the first goal, in seconds from the video's start (None: no goal).
    failure: why the match failed (match.py exits non-zero), None for a match that ran; it
    heads summary.md and is summary.json's "failure".
    extra: more keys for summary.json (the arena's ground-truth hash).
    messages: the recording's messages, {topic: [(log time ns, message)]}, when the caller
    kept them (the arena); None: read back from recording_path.

    Raises:
        ValueError: messages given, and the file's index counts other messages for a topic.
    """
    with collector_paused():          # the recording's objects stay alive (recording.py)
        recording = (read_recording(recording_path) if messages is None
                     else verified(recording_path, messages))
        summary = summarise(recording, robot_count, camera_images)
        summary.node_cpu_percent = cpu
        summary.total_cpu_percent = float(sum(cpu.values()))
        summary.restarts = {k: v for k, v in restarts.items() if v}
        summary.supervisor_events = events
        (out_dir / 'summary.json').write_text(json.dumps(
            asdict(summary) | {'failure': failure} | (extra or {}), indent=2))
        failed = '' if failure is None else f'**Match failed:** {failure}\n\n'
        (out_dir / 'summary.md').write_text(f'# {title}\n\n{failed}' + format_table(summary))
        (out_dir / 'score.txt').write_text(f'{summary.score_ours} {summary.score_theirs}\n')
        plot_trails(recording, out_dir / 'trails.png', title)
        plot_flood_fill(recording, out_dir / 'flood_fill.png')
        if video_path is not None and video_path.is_file() and highlight_at_s is not None:
            write_highlight_gif(video_path, out_dir / HIGHLIGHT_NAME, highlight_at_s)
        return summary
