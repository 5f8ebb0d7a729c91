"""Footprint gaps for whole trails at once (roboroos_common.contacts): the same as pair by pair,
and contact episodes that end where the samples between were far apart."""
import math

import numpy as np
import pytest

from roboroos_common import contacts, field


def _point_in_footprint(px, py, sample) -> bool:
    c, s = math.cos(sample.heading_rad), math.sin(sample.heading_rad)
    dx, dy = px - sample.x_m, py - sample.y_m
    return (abs(dx * c + dy * s) <= field.ROBOT_LENGTH_M / 2 + 1e-12
            and abs(-dx * s + dy * c) <= field.ROBOT_WIDTH_M / 2 + 1e-12)


def test_batch_gaps_equal_the_pairwise_gaps_and_find_every_overlap():
    rng = np.random.default_rng(7)
    a = [contacts.Sample(0.0, *rng.uniform(-0.2, 0.2, 2), rng.uniform(-4, 4)) for _ in range(300)]
    b = [contacts.Sample(0.0, *rng.uniform(-0.2, 0.2, 2), rng.uniform(-4, 4)) for _ in range(300)]
    gaps = contacts.footprint_gaps_m([s.x_m for s in a], [s.y_m for s in a],
                                     [s.heading_rad for s in a], [s.x_m for s in b],
                                     [s.y_m for s in b], [s.heading_rad for s in b])
    for gap, first, second in zip(gaps, a, b, strict=True):
        assert gap == contacts.footprint_gap_m(first, second)
        assert gap == pytest.approx(contacts.footprint_gap_m(second, first), abs=1e-15)
        xs, ys = contacts.robot_corners(np.array([first.x_m]), np.array([first.y_m]),
                                        np.array([first.heading_rad]))
        inside = any(_point_in_footprint(x, y, second)
                     for x, y in zip(xs[0], ys[0], strict=True))
        if inside:                        # a corner of one inside the other: they overlap
            assert gap == 0.0
        if gap > 0.0:
            assert not inside


def test_corners_lie_on_the_footprint_front_left_first_and_anticlockwise():
    xs, ys = contacts.robot_corners(np.array([0.3, -1.0]), np.array([0.2, 0.5]),
                                    np.array([math.pi / 2, 0.0]))
    half_l, half_w = field.ROBOT_LENGTH_M / 2, field.ROBOT_WIDTH_M / 2
    # facing +y: its front left is toward -x
    assert xs[0].tolist() == pytest.approx([0.3 - half_w, 0.3 - half_w, 0.3 + half_w,
                                            0.3 + half_w])
    assert ys[0].tolist() == pytest.approx([0.2 + half_l, 0.2 - half_l, 0.2 - half_l,
                                            0.2 + half_l])
    assert xs[1].tolist() == pytest.approx([-1.0 + half_l, -1.0 - half_l, -1.0 - half_l,
                                            -1.0 + half_l])


def test_point_segment_distance_of_numbers_and_of_arrays_alike():
    assert contacts.point_segment_distance(0.0, 1.0, -1.0, 0.0, 1.0, 0.0) == 1.0   # beside
    assert contacts.point_segment_distance(4.0, 4.0, -1.0, 0.0, 1.0, 0.0) == 5.0   # past b
    assert contacts.point_segment_distance(3.0, 4.0, 0.0, 0.0, 0.0, 0.0) == 5.0    # a point
    rng = np.random.default_rng(5)
    px, py, ax, ay, bx, by = rng.uniform(-1, 1, (6, 50))
    batch = contacts.point_segment_distance(px, py, ax, ay, bx, by)
    assert batch.tolist() == [contacts.point_segment_distance(*v)
                              for v in zip(px, py, ax, ay, bx, by, strict=True)]
    # broadcast: many points against one segment (metrics' obstacle centres against a path)
    assert contacts.point_segment_distance(px, py, 0.1, 0.2, 0.3, 0.4).shape == (50,)


def test_an_episode_ends_at_samples_too_far_apart_to_be_tested():
    # touch, 1 m apart (beyond the near-centres cut, never tested one by one), touch: two
    mine = [contacts.Sample(0.1 * k, 0.0, 0.0, 0.0) for k in range(3)]
    other = [contacts.Sample(0.1 * k, x, 0.0, 0.0)
             for k, x in enumerate([field.ROBOT_LENGTH_M, 1.0, field.ROBOT_LENGTH_M])]
    assert len(contacts.contact_episodes(mine, {'theirs': other})) == 2
    # within the release distance in between: one
    other[1] = contacts.Sample(0.1, field.ROBOT_LENGTH_M + 0.01, 0.0, 0.0)
    assert len(contacts.contact_episodes(mine, {'theirs': other})) == 1
    assert contacts.contact_episodes(mine, {'theirs': []}) == []
