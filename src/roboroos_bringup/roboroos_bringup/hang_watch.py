"""A node that runs and says nothing: the match has it killed, and the supervisor restarts it.

The supervisor (supervisor.py) sees exits only. Seen once in tests/graph/test_faults.py
(2026-12-25): after the camera and then vision were killed -9 and restarted, the new vision
process spun in rcl take on its image subscription without ever getting an image (a Fast DDS
reader stuck after a killed shared-memory writer, as in eProsima/Fast-DDS#5053), at 46 % of a
core, for the rest of the match: no frame, no packet, every robot halted, and the test timed out.
A fresh process reads again. No ROS and no clock here: match.py passes monotonic seconds.
"""

# vision's silence (s) that counts as a hang once it and the camera have run that long: a
# restarted camera or vision is back within 2-6 s (tests/graph/test_faults.py recovery tables),
# a SIGSTOP lasts 2 s there
VISION_HANG_S = 10.0


def quiet_s(last_output_s: float | None, started_s: float, now_s: float) -> float:
    """How long a node started at started_s has said nothing: since its start or its last output
    at last_output_s (None: none yet), whichever is later."""
    return now_s - (started_s if last_output_s is None else max(last_output_s, started_s))


def hung(last_output_s: float | None, started_s: float, upstream_started_s: float,
         now_s: float, hang_s: float) -> bool:
    """True when the node (as quiet_s) has said nothing for hang_s while its upstream, started at
    upstream_started_s, has run for hang_s too (a restarted upstream explains a silence)."""
    return (quiet_s(last_output_s, started_s, now_s) >= hang_s
            and now_s - upstream_started_s >= hang_s)
