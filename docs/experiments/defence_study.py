#!/usr/bin/env python3
"""Defence study (helper A, issue 15): their attacker with the ball in our half.

One long team-against-team arena run per variant (model vision, the referee on): while the
referee says PLAY, every trial puts the ball at a seeded random spot of our half, their robot 1
behind it on the line from our goal centre (ready to shoot), their 2-4 and our 1-4 at seeded
random spots, our keeper at its guard point; then plays up to --trial-s and records whether
the ball entered our goal (and who touched it last), entered theirs, or neither. The same seed
gives every variant the same placements, so variants compare trial by trial.

    .venv/bin/python docs/experiments/defence_study.py improved \
        docs/experiments/keeper_all.yaml --trials 80 --seed 1

A 2x60 s match against the paper team concedes about 0.35 goals, so 20 paired matches cannot
show a change of a tenth; 80 trials here concede about 12 and pair trial by trial. Not a
substitute for matches: the placements are ours, and the rest of a match is left out.
"""
import argparse
import json
import math
import sys
from pathlib import Path

import numpy as np

from roboroos_arena import tournament
from roboroos_arena.engine import Arena
from roboroos_bringup import match_metrics
from roboroos_bringup.variants import load_variant
from roboroos_common import field
from roboroos_common.vocabulary import RobotPose, Stage, Team
from roboroos_sim.placements import Placement

HALF_L = field.FIELD_LENGTH_M / 2.0
HALF_W = field.FIELD_WIDTH_M / 2.0


class Obs:
    """What match_metrics.touches_ball reads of a robot / the ball."""
    def __init__(self, team, rid, x, y, heading):
        self.team, self.id, self.x, self.y, self.heading = int(team), rid, x, y, heading


def free_spot(rng, taken: list, x_low_m: float, x_high_m: float) -> tuple[float, float]:
    """A seeded spot outside both defence areas, 0.25 m from every spot taken (then taken)."""
    while True:
        x, y = rng.uniform(x_low_m, x_high_m), rng.uniform(-HALF_W + 0.12, HALF_W - 0.12)
        if field.in_defence_area(x, y, ours=True) or field.in_defence_area(x, y, ours=False):
            continue
        if all(math.hypot(x - p, y - q) > 0.25 for p, q in taken):
            taken.append((x, y))
            return x, y


def placements(seed: int, trials: int):
    """Per trial: the ball (m) and the robots' poses, from the seed."""
    rng = np.random.default_rng(seed)
    out = []
    for _ in range(trials):
        while True:
            bx = rng.uniform(-1.05, -0.35)
            by = rng.uniform(-0.55, 0.55)
            if bx > -HALF_L + field.DEFENCE_AREA_DEPTH_M + 0.05 or abs(by) > 0.35:
                break
        gx, gy = -HALF_L, 0.0
        d = math.hypot(bx - gx, by - gy)
        ux, uy = (bx - gx) / d, (by - gy) / d
        back = rng.uniform(0.16, 0.30)
        ax, ay = bx + ux * back, by + uy * back
        ax = min(max(ax, -HALF_L + 0.1), HALF_L - 0.1)
        ay = min(max(ay, -HALF_W + 0.1), HALF_W - 0.1)
        robots = [RobotPose(Team.THEIRS, 1, ax, ay, math.atan2(-uy, -ux))]
        taken = [(bx, by), (ax, ay)]
        for rid in (2, 3, 4):
            x, y = free_spot(rng, taken, -1.0, 0.9)
            robots.append(RobotPose(Team.THEIRS, rid, x, y, rng.uniform(-math.pi, math.pi)))
        for rid in (1, 2, 3, 4):
            x, y = free_spot(rng, taken, -1.0, 0.5)
            robots.append(RobotPose(Team.OURS, rid, x, y, rng.uniform(-math.pi, math.pi)))
        ky = max(-0.29, min(0.29, by))
        robots.append(RobotPose(Team.OURS, 0, -HALF_L + 0.10, ky, math.pi / 2.0))
        out.append(((bx, by), tuple(robots)))
    return out


def run(variant: str, seed: int, trials: int, trial_s: float) -> list[dict]:
    spec = tournament.MatchSpec(
        pairing=f'{variant}:paper', variant=variant, variant_params=load_variant(variant),
        opponent='paper', index=0, seed=seed, half_length_s=3600.0, halves=1, vision='model',
        timeout_s=1e9, opponent_params=load_variant('paper'))
    arena = Arena(tournament.spec_config(spec))

    def playing() -> bool:
        return arena.referee.state.stage == Stage.PLAY
    results = []
    for index, (ball, robots) in enumerate(placements(seed, trials)):
        if not arena.run_until(playing, 60.0):
            raise RuntimeError('no PLAY within 60 s')
        pending = arena.place(Placement(robots=robots, ball_xy_m=ball))
        arena.run_until(pending.done, 1.0)
        against0 = arena.referee.state.score_theirs
        ours0 = arena.referee.state.score_ours
        last = None
        outcome = 'none'
        end = arena.time_s + trial_s
        while arena.time_s < end:
            arena.run_until(lambda: False, 0.01)
            snap = arena.world.snapshot()
            b = snap.ball
            ball_obs = Obs(0, 0, b.x_m, b.y_m, 0.0)
            touching = []
            for r in snap.robots:
                o = Obs(r.team, r.robot_id, r.x_m, r.y_m, r.heading_rad)
                if match_metrics.touches_ball(o, ball_obs):
                    touching.append((int(r.team), r.robot_id,
                                     math.hypot(r.x_m - b.x_m, r.y_m - b.y_m)))
            if touching:
                last = min(touching, key=lambda t: t[2])[:2]
            state = arena.referee.state
            if state.score_theirs > against0:
                outcome = 'against'
            elif state.score_ours > ours0:
                outcome = 'for'
            elif state.stage != Stage.PLAY:
                outcome = 'stopped'
            if outcome != 'none':
                break
        own = outcome == 'against' and last is not None and last[0] == int(Team.OURS)
        results.append({'trial': index, 'outcome': outcome, 'last_touch': last, 'own': own,
                        'time_s': round(trial_s - (end - arena.time_s), 2)})
    return results


def main() -> int:
    parser = argparse.ArgumentParser()
    parser.add_argument('variants', nargs='+')
    parser.add_argument('--trials', type=int, default=60)
    parser.add_argument('--trial-s', type=float, default=6.0)
    parser.add_argument('--seed', type=int, default=1)
    parser.add_argument('--out', type=Path, default=Path('out/defence_study'))
    args = parser.parse_args()
    args.out.mkdir(parents=True, exist_ok=True)
    table = {}
    for variant in args.variants:
        path = args.out / f'{Path(variant).stem}_{args.seed}_{args.trials}_{args.trial_s}.json'
        if path.exists():
            rows = json.loads(path.read_text())
        else:
            rows = run(variant, args.seed, args.trials, args.trial_s)
            path.write_text(json.dumps(rows))
        table[variant] = rows
        n = len(rows)
        against = sum(r['outcome'] == 'against' for r in rows)
        own = sum(r['own'] for r in rows)
        scored = sum(r['outcome'] == 'for' for r in rows)
        print(f'{variant}: {n} trials, conceded {against} ({against / n:.2f}), own goals {own}, '
              f'scored {scored}, stopped {sum(r["outcome"] == "stopped" for r in rows)}')
    first = args.variants[0]
    for variant in args.variants[1:]:
        a = np.array([r['outcome'] == 'against' for r in table[first]], float)
        b = np.array([r['outcome'] == 'against' for r in table[variant]], float)
        d = b - a
        rng = np.random.default_rng(0)
        boots = [d[rng.integers(0, len(d), len(d))].mean() for _ in range(2000)]
        print(f'{variant} minus {first}: conceded per trial {d.mean():+.3f} '
              f'[{np.percentile(boots, 2.5):+.3f}, {np.percentile(boots, 97.5):+.3f}] '
              f'(worse {int((d > 0).sum())}, better {int((d < 0).sum())})')
    return 0


if __name__ == '__main__':
    sys.exit(main())
