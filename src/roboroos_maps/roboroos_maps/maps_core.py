"""MAPS as one object (paper 2.3): vision frames and the referee in, a plan per frame out.

No ROS and no clock: maps_node (wall clock over DDS) and the arena (simulated clock) call the same
steps. on_frame(frame, now_s) runs the frame through world.WorldTracker (last good data, honest
ages; now_s is the receiver's clock the capture stamps are on) and, when the frame gives a world,
plans on it (planner.Planner) with the last referee view. field_grid() is the team potential of
the last world on a grid of field_resolution_m, scaled 0..100 with forbidden cells (off the table,
our defence area) at 100, as /maps/potential_field shows it.
"""
import math
from dataclasses import dataclass

import numpy as np

from roboroos_common import field
from roboroos_maps import potential_field
from roboroos_maps.planner import Plan, Planner, RefereeView
from roboroos_maps.world import FrameObs, UpdateResult, WorldState, WorldTracker


@dataclass(frozen=True)
class FramePlan:
    """What one frame gave: the tracker's result and the plan (None: no world, nothing sent)."""

    update: UpdateResult
    plan: Plan | None


class MapsCore:
    """Tracker and planner of maps_node; config is a parameters.MapsNodeConfig."""

    def __init__(self, config):
        self.planner = Planner(config.planner_config(), config.field_config())
        tracker = config.tracker_config()
        self.tracker = WorldTracker(tracker.position_tolerance_m, tracker.max_future_stamp_s)
        self.referee: RefereeView | None = None
        self.last_world: WorldState | None = None
        self.frames_planned = 0
        self.frames_rejected = 0
        self._configure_grid(config.field_resolution_m)

    def configure(self, config) -> None:
        """A runtime update of every setting."""
        self.planner.reconfigure(config.planner_config(), config.field_config())
        self.tracker.configure(config.tracker_config())
        self._configure_grid(config.field_resolution_m)

    def _configure_grid(self, resolution_m: float) -> None:
        self.field_resolution_m = resolution_m
        cols = math.ceil(field.FIELD_LENGTH_M / resolution_m - 1e-9)
        rows = math.ceil(field.FIELD_WIDTH_M / resolution_m - 1e-9)
        xs = -field.HALF_LENGTH_M + (np.arange(cols) + 0.5) * resolution_m
        ys = -field.HALF_WIDTH_M + (np.arange(rows) + 0.5) * resolution_m
        grid_x, grid_y = np.meshgrid(xs, ys)
        self._field_points = np.stack([grid_x, grid_y], axis=-1)
        outside = ((np.abs(grid_x) > field.HALF_LENGTH_M)
                   | (np.abs(grid_y) > field.HALF_WIDTH_M))
        defence = ((grid_x + field.HALF_LENGTH_M <= field.DEFENCE_AREA_DEPTH_M)
                   & (np.abs(grid_y) <= field.DEFENCE_AREA_WIDTH_M / 2.0))
        self._field_forbidden = outside | defence

    def on_frame(self, frame: FrameObs, now_s: float) -> FramePlan:
        """One converted vision frame received at now_s; plans when it gives a world."""
        update = self.tracker.update(frame, now_s)
        if update.world is None:
            self.frames_rejected += 1
            return FramePlan(update, None)
        self.last_world = update.world
        self.frames_planned += 1
        return FramePlan(update, self.planner.plan(update.world, self.referee))

    def on_malformed(self) -> None:
        """A frame the shell could not convert."""
        self.frames_rejected += 1

    def field_grid(self) -> np.ndarray:
        """The team potential of the last world, scaled 0..100 (rows along +y)."""
        values = (None if self.last_world is None
                  else self.planner.team_field(self.last_world, self._field_points))
        if values is None:
            values = np.full(self._field_points.shape[:2], np.inf)
        return potential_field.scale_to_occupancy(values, self._field_forbidden)
