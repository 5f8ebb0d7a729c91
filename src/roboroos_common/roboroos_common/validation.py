"""Fields and range checks shared by the config dataclasses of every package (no ROS).

A node's parameters are a frozen dataclass whose fields are made with param(default,
description) (roboroos_common.params declares them on the node); each config's validate() returns
a list of problems, each naming the field by the name it has from the node's config/*.yaml to the
core, with its value; an empty list means usable. Both are plain Python, so any driver (a node,
the arena, scripts/match.py checking a config before it starts anything) can build and check them.
"""
import dataclasses
import math
from typing import Any


def param(default: Any, description: str) -> Any:
    """A dataclass field that is also a ROS parameter; description names the unit."""
    return dataclasses.field(default=default, metadata={'description': description})


def field_errors(config, positive: tuple[str, ...] = (),
                 non_negative: tuple[str, ...] = ()) -> list[str]:
    """Problems of the named float fields of config: finite and > 0, or finite and >= 0."""
    errors = []
    for name in positive:
        value = getattr(config, name)
        if not (math.isfinite(value) and value > 0.0):
            errors.append(f'{name} {value} must be > 0')
    for name in non_negative:
        value = getattr(config, name)
        if not (math.isfinite(value) and value >= 0.0):
            errors.append(f'{name} {value} must be >= 0')
    return errors
