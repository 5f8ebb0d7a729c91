"""Which vision frame each command list goes out with: the PC's side of paper section 2.4.

"The PC transmits packet information each frame": the poses and ball of the frame MAPS planned
from, with the commands MAPS made from it. MAPS copies that frame's number and capture stamp into
its command list (docs/maps_rf.md, Packet assembly); the transmitter pairs the list with the
tracked world of the same frame number. Frames and command lists reach the transmitter by two
paths (two DDS topics in the graph), so either can come first:

- frame N is among the last frame_buffer worlds: matched at once (the usual case);
- the list is newer than every buffered frame (it overtook its own frame): it waits, and the
  first world at or past its number releases it; more than frame_buffer lists waiting: the
  oldest goes with what is there;
- frame N is not here (dropped, rejected or pushed out): the newest buffered frame before N,
  else the newest of all, else (no frame yet) an empty world whose poses are all invalid.

No clock is read: received_s is the caller's time of arrival (rf_node: time.monotonic), carried
through so the channel delay runs from the moment the list reached the transmitter.
"""
import collections
from dataclasses import dataclass

from roboroos_common import field
from roboroos_maps.planner import Command
from roboroos_maps.world import WorldState

EMPTY_WORLD = WorldState(0.0, 0, (None,) * field.TEAM_SIZE, (None,) * field.TEAM_SIZE, None)


@dataclass(frozen=True)
class MatcherConfig:
    """FrameMatcher settings."""

    frame_buffer: int = 16   # vision worlds kept, and command lists allowed to wait

    def validate(self) -> list[str]:
        if self.frame_buffer < 1:
            return [f'frame_buffer={self.frame_buffer} must be >= 1']
        return []


@dataclass(frozen=True)
class CommandListIn:
    """A command list as it reached the transmitter.

    frame_number and capture_stamp_s are those of the vision frame it was planned from;
    received_s is the arrival time on the caller's clock (s).
    """

    frame_number: int
    capture_stamp_s: float
    commands: tuple[Command, ...]
    received_s: float


@dataclass(frozen=True)
class Match:
    """A command list and the world it goes out with.

    world_frame_number is the frame that world is from (None: no frame had come, EMPTY_WORLD).
    """

    command_list: CommandListIn
    world: WorldState
    world_frame_number: int | None

    @property
    def exact(self) -> bool:
        """The world is the frame the list was planned from."""
        return self.world_frame_number == self.command_list.frame_number


class FrameMatcher:
    """Buffers tracked worlds by frame number and pairs command lists with them."""

    def __init__(self, frame_buffer: int = MatcherConfig.frame_buffer):
        errors = MatcherConfig(frame_buffer).validate()
        if errors:
            raise ValueError('; '.join(errors))
        self._frame_buffer = frame_buffer
        # insertion order: the last entry is the newest world
        self._worlds: collections.OrderedDict[int, WorldState] = collections.OrderedDict()
        self._waiting: dict[int, CommandListIn] = {}

    @property
    def waiting(self) -> int:
        """Command lists waiting for their frame."""
        return len(self._waiting)

    def add_world(self, world: WorldState) -> tuple[Match, ...]:
        """Buffer the world of one accepted frame; returns the waiting lists it releases.

        Released lists are those whose frame number is at most this world's, oldest first, each
        with the newest buffered world not after its own frame.
        """
        self._worlds[world.frame_number] = world
        self._worlds.move_to_end(world.frame_number)
        while len(self._worlds) > self._frame_buffer:
            self._worlds.popitem(last=False)
        released = []
        for frame_number in sorted(self._waiting):
            if frame_number > world.frame_number:
                continue
            released.append(self._match(self._waiting.pop(frame_number)))
        return tuple(released)

    def add_commands(self, command_list: CommandListIn) -> tuple[Match, ...]:
        """Take one command list; returns the matches ready to transmit, in order.

        Usually one: this list. None when it waits for its frame, or the oldest waiting list
        when more than frame_buffer wait.
        """
        frame_number = command_list.frame_number
        newest = next(reversed(self._worlds), None)
        if frame_number not in self._worlds and newest is not None and frame_number > newest:
            self._waiting[frame_number] = command_list
            released = []
            while len(self._waiting) > self._frame_buffer:
                released.append(self._match(self._waiting.pop(min(self._waiting))))
            return tuple(released)
        return (self._match(command_list),)

    def _match(self, command_list: CommandListIn) -> Match:
        """The buffered world of the list's frame, else the newest before it, else the newest."""
        frame_number = command_list.frame_number
        if frame_number in self._worlds:
            chosen = frame_number
        elif not self._worlds:
            return Match(command_list, EMPTY_WORLD, None)
        else:
            earlier = [n for n in self._worlds if n <= frame_number]
            chosen = max(earlier) if earlier else next(reversed(self._worlds))
        return Match(command_list, self._worlds[chosen], chosen)
