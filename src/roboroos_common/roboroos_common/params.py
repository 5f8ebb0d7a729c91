"""Node parameters from one frozen dataclass: declared with descriptions, validated, updatable.

A node's configuration is a frozen dataclass whose fields are made with param(default, description)
and which has validate() -> list[str]. declare_config() declares every field as a ROS parameter
(the description carries the unit), reads them back and refuses to start on errors;
watch_config() rejects a runtime update that would fail validate() or change a parameter fixed at
start-up, and hands good ones to the node.
"""
import dataclasses
from collections.abc import Callable, Collection
from typing import TypeVar

from rcl_interfaces.msg import ParameterDescriptor, SetParametersResult
from rclpy.node import Node

from roboroos_common.node_main import StartupError
from roboroos_common.validation import param  # noqa: F401 - the nodes' one import

ConfigT = TypeVar('ConfigT')


def declare_config(node: Node, config_type: type[ConfigT]) -> ConfigT:
    """Declare every field of config_type on node and return the validated values.

    Raises:
        StartupError: a value has the wrong type or validate() reports errors.
    """
    values = {}
    for field in dataclasses.fields(config_type):
        descriptor = ParameterDescriptor(description=field.metadata.get('description', ''))
        try:
            values[field.name] = node.declare_parameter(
                field.name, field.default, descriptor).value
        except Exception as error:  # rclpy raises several types for a mistyped override
            raise StartupError(f'parameter {field.name}: {error}') from error
    config = config_type(**values)
    errors = config.validate()
    if errors:
        raise StartupError('invalid parameters: ' + '; '.join(errors))
    node.get_logger().info('configuration: ' + ', '.join(
        f'{name}={value!r}' for name, value in dataclasses.asdict(config).items()))
    return config


def watch_config(node: Node, current: Callable[[], ConfigT],
                 apply: Callable[[ConfigT], None], fixed_at_start: Collection[str] = ()) -> None:
    """Accept runtime parameter updates that keep the configuration valid; reject the rest.

    Args:
        node: the node whose parameters are watched.
        current: returns the configuration now in force.
        apply: takes an accepted configuration (called in the executor's thread).
        fixed_at_start: names that may not change after start-up (setting the value they
            already have is accepted).
    """
    def on_set(parameters) -> SetParametersResult:
        changes = {p.name: p.value for p in parameters}
        config = current()
        fixed = [name for name in changes if name in fixed_at_start
                 and changes[name] != getattr(config, name)]
        if fixed:
            return SetParametersResult(successful=False,
                                       reason=f'{", ".join(fixed)} can only be set at start-up')
        try:
            candidate = dataclasses.replace(config, **changes)
        except TypeError as error:
            return SetParametersResult(successful=False, reason=str(error))
        errors = candidate.validate()
        if errors:
            node.get_logger().warning('rejected parameter update: ' + '; '.join(errors))
            return SetParametersResult(successful=False, reason='; '.join(errors))
        apply(candidate)
        return SetParametersResult(successful=True)

    node.add_on_set_parameters_callback(on_set)
