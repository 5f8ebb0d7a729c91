"""Entry-point plumbing shared by every roboroos node (Jazzy habits from ros2/demos).

run_node() keeps freed large blocks in the heap (allocator.py), initialises rclpy, builds the
node, spins it, treats Ctrl-C, SIGTERM (ExternalShutdownException), and the RCLError or pybind
RuntimeError that a SIGINT can raise in the middle of a wait or a take as a normal exit, and
always destroys the node and shuts rclpy down.
"""
from collections.abc import Callable

import rclpy
from rclpy.executors import ExternalShutdownException
from rclpy.node import Node

from roboroos_common import allocator


class StartupError(RuntimeError):
    """A node cannot start (bad parameters, missing hardware); the message says why."""


def run_node(make_node: Callable[[], Node], args=None) -> int:
    """Build the node with make_node() and spin it until shutdown; returns the exit code."""
    allocator.keep_freed_blocks()
    rclpy.init(args=args)
    node = None
    code = 0
    try:
        node = make_node()
        rclpy.spin(node)
    except StartupError as error:
        rclpy.logging.get_logger('roboroos').fatal(str(error))
        code = 1
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    except (rclpy._rclpy_pybind11.RCLError, RuntimeError):
        if rclpy.ok():
            raise
        # the context was shut down by a signal in the middle of a wait or a take: normal exit
    finally:
        if node is not None:
            close = getattr(node, 'close', None)
            if close is not None:
                close()
            node.destroy_node()
        rclpy.try_shutdown()
    return code

