"""Range checks shared by the config dataclasses of every package (no ROS).

Each config's validate() returns a list of problems, each naming the field by the name it has
from the node's config/*.yaml to the core, with its value; an empty list means usable.
"""
import math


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
