"""The subset of the `ros2` command line that roboroos users need, for machines without ros2cli.

PyPI has no ros2cli, so `scripts/ros2` runs this module. It keeps the real CLI's syntax and output
shape, and is built on rclpy's own graph API. Where a real `ros2` is installed, use that instead.

    ros2 run PKG EXE [args ...]
    ros2 node list
    ros2 topic list [-t]
    ros2 topic info TOPIC
    ros2 topic echo TOPIC [TYPE] [--once] [--truncate-length N]
    ros2 topic hz TOPIC [--window N]
    ros2 param get NODE NAME
"""
import argparse
import importlib
import math
import os
import sys
import time
from collections import deque

from roboroos_common.launching import ExecutableNotFound, find_executable

_CLI_NODE_PREFIX = '_ros2cli_'
TOPIC_WAIT_S = 8.0            # topic info waits this long (s) for the topic to be discovered
# The rmw's node name for an endpoint whose participant has not yet told us its nodes (they come
# in that participant's ros_discovery_info sample, which can arrive after its endpoints)
NODE_NAME_UNKNOWN = '_NODE_NAME_UNKNOWN_'
# node list waits this long (s) for every endpoint's node to be named: longer than Fast DDS's 3 s
# heartbeat period, after which a lost ros_discovery_info sample is sent again
NODE_NAMES_WAIT_S = 8.0


def cmd_run(args) -> int:
    try:
        path = find_executable(args.package, args.executable)
    except ExecutableNotFound as error:
        print(error, file=sys.stderr)
        return 1
    os.environ.setdefault('ROS_AUTOMATIC_DISCOVERY_RANGE', 'LOCALHOST')
    os.execv(str(path), [str(path)] + args.argv)
    return 0  # not reached


class _Graph:
    """An rclpy node used only to look at the graph; waits for discovery before asking."""

    def __init__(self, spin_time_s: float):
        import rclpy
        from rclpy.executors import SingleThreadedExecutor
        self.rclpy = rclpy
        rclpy.init()
        self.node = rclpy.create_node(f'{_CLI_NODE_PREFIX}{os.getpid()}',
                                      start_parameter_services=False)
        self.executor = SingleThreadedExecutor()
        self.executor.add_node(self.node)
        self.spin_for(spin_time_s)

    def spin_for(self, duration_s: float) -> None:
        deadline = time.monotonic() + duration_s
        while time.monotonic() < deadline:
            self.executor.spin_once(timeout_sec=min(0.05, max(0.0, deadline - time.monotonic())))

    def spin_until(self, condition, limit_s: float) -> None:
        """Spin until condition() holds or limit_s has passed."""
        deadline = time.monotonic() + limit_s
        while not condition() and time.monotonic() < deadline:
            self.spin_for(0.1)

    def settled(self, query, quiet_s: float = 1.0, limit_s: float = 6.0):
        """query() once its answer has not changed for quiet_s (discovery trickles in)."""
        answer = query()
        stable_since = time.monotonic()
        deadline = stable_since + limit_s
        while time.monotonic() - stable_since < quiet_s and time.monotonic() < deadline:
            self.spin_for(0.1)
            latest = query()
            if latest != answer:
                answer, stable_since = latest, time.monotonic()
        return answer

    def endpoints_named(self) -> bool:
        """Whether every endpoint seen so far belongs to a node whose name has arrived."""
        node = self.node
        for topic, _types in node.get_topic_names_and_types():
            endpoints = (node.get_publishers_info_by_topic(topic)
                         + node.get_subscriptions_info_by_topic(topic))
            if any(info.node_name == NODE_NAME_UNKNOWN for info in endpoints):
                return False
        return True

    def close(self) -> None:
        self.node.destroy_node()
        self.rclpy.try_shutdown()


def _resolve_type(type_name: str):
    """'pkg/msg/Type' (or 'pkg/Type') -> the message class."""
    parts = type_name.split('/')
    if len(parts) == 2:
        parts = [parts[0], 'msg', parts[1]]
    if len(parts) != 3:
        raise ValueError(f'The passed message type {type_name!r} is invalid')
    module = importlib.import_module(f'{parts[0]}.{parts[1]}')
    return getattr(module, parts[2])


def cmd_node_list(args) -> int:
    graph = _Graph(args.spin_time)
    try:
        # a CI run listed only the test's probe node although the node it had just echoed was
        # up: its endpoints were known, its ros_discovery_info sample not yet
        graph.spin_until(graph.endpoints_named, NODE_NAMES_WAIT_S)
        names = graph.settled(lambda: sorted({
            ns.rstrip('/') + '/' + name
            for name, ns in graph.node.get_node_names_and_namespaces()
            if not name.startswith(_CLI_NODE_PREFIX)}))
    finally:
        graph.close()
    print('\n'.join(names))
    return 0


def cmd_topic_list(args) -> int:
    graph = _Graph(args.spin_time)
    try:
        topics = graph.settled(lambda: sorted(graph.node.get_topic_names_and_types()))
    finally:
        graph.close()
    for name, types in topics:
        print(f'{name} [{", ".join(types)}]' if args.show_types else name)
    return 0


def cmd_topic_info(args) -> int:
    graph = _Graph(args.spin_time)
    node = graph.node

    def info():
        types = dict(node.get_topic_names_and_types()).get(args.topic)
        if not types:
            return None
        return (tuple(types), len(node.get_publishers_info_by_topic(args.topic)),
                len(node.get_subscriptions_info_by_topic(args.topic)))

    try:
        # discovery of a topic can take longer than the spin time on a loaded machine (a CI
        # run: 'topic list' saw it, the 'topic info' after it did not): wait for it, then
        # for its counts to settle
        graph.spin_until(lambda: info() is not None, TOPIC_WAIT_S)
        answer = graph.settled(info)
    finally:
        graph.close()
    if answer is None:
        print(f"Unknown topic '{args.topic}'", file=sys.stderr)
        return 1
    types, publishers, subscribers = answer
    print(f'Type: {", ".join(types)}')
    print(f'Publisher count: {publishers}')
    print(f'Subscription count: {subscribers}')
    return 0


def _subscription_qos(graph: _Graph, topic: str):
    """QoS that matches every publisher: best effort if any is, transient local if all are."""
    from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy
    infos = graph.node.get_publishers_info_by_topic(topic)
    qos = QoSProfile(depth=10)
    if any(i.qos_profile.reliability == ReliabilityPolicy.BEST_EFFORT for i in infos):
        qos.reliability = ReliabilityPolicy.BEST_EFFORT
    if infos and all(i.qos_profile.durability == DurabilityPolicy.TRANSIENT_LOCAL
                     for i in infos):
        qos.durability = DurabilityPolicy.TRANSIENT_LOCAL
    return qos


def _topic_class(graph: _Graph, topic: str, type_name: str | None, wait_s: float):
    deadline = time.monotonic() + wait_s
    while type_name is None:
        types = dict(graph.node.get_topic_names_and_types()).get(topic)
        if types:
            type_name = types[0]
        elif time.monotonic() > deadline:
            raise LookupError(f'Could not determine the type for the passed topic {topic!r}')
        else:
            graph.spin_for(0.1)
    return _resolve_type(type_name)


def _yaml_scalar(value, truncate_length: int | None) -> str:
    if isinstance(value, bool):
        return 'true' if value else 'false'
    if isinstance(value, float):
        if math.isnan(value):
            return '.nan'
        if math.isinf(value):
            return '.inf' if value > 0 else '-.inf'
        return repr(value)
    if isinstance(value, str):
        if truncate_length is not None and len(value) > truncate_length:
            value = value[:truncate_length] + '...'
        return "''" if value == '' else (repr(value) if value[0] in "'\"!&*-?{}[]|>%@`#,:"
                                         or value.strip() != value else value)
    return str(value)


def message_to_yaml(msg, truncate_length: int | None = 128, indent: str = '') -> str:
    """A message in the block-YAML layout of `ros2 topic echo`."""
    lines = []
    for field in msg.get_fields_and_field_types():
        value = getattr(msg, field)
        lines.extend(_field_lines(field, value, truncate_length, indent))
    return ''.join(lines)


def _field_lines(field: str, value, truncate_length, indent: str) -> list[str]:
    if hasattr(value, 'get_fields_and_field_types'):
        return [f'{indent}{field}:\n', message_to_yaml(value, truncate_length, indent + '  ')]
    if isinstance(value, (list, tuple)) or hasattr(value, 'tolist'):
        items = value.tolist() if hasattr(value, 'tolist') else list(value)
        if isinstance(items, bytes):
            items = list(items)
        if not items:
            return [f'{indent}{field}: []\n']
        shown = items
        if truncate_length is not None and len(items) > truncate_length:
            shown = items[:truncate_length]
        lines = [f'{indent}{field}:\n']
        for item in shown:
            if hasattr(item, 'get_fields_and_field_types'):
                body = message_to_yaml(item, truncate_length, indent + '  ')
                lines.append(f'{indent}- ' + body[len(indent) + 2:])
            else:
                lines.append(f'{indent}- {_yaml_scalar(item, truncate_length)}\n')
        if len(shown) < len(items):
            lines.append(f"{indent}- '...'\n")
        return lines
    if isinstance(value, bytes):
        return _field_lines(field, list(value), truncate_length, indent)
    return [f'{indent}{field}: {_yaml_scalar(value, truncate_length)}\n']


def cmd_topic_echo(args) -> int:
    graph = _Graph(args.spin_time)
    try:
        try:
            msg_class = _topic_class(graph, args.topic, args.message_type, wait_s=5.0)
        except (LookupError, ValueError, ImportError, AttributeError) as error:
            print(error, file=sys.stderr)
            return 1
        received = deque()
        graph.node.create_subscription(msg_class, args.topic, lambda msg: received.append(msg),
                                       _subscription_qos(graph, args.topic))
        while True:
            graph.spin_for(0.05)
            while received:
                sys.stdout.write(message_to_yaml(received.popleft(), args.truncate_length)
                                 + '---\n')
                sys.stdout.flush()
                if args.once:
                    return 0
    except KeyboardInterrupt:
        return 0
    finally:
        graph.close()


def cmd_topic_hz(args) -> int:
    graph = _Graph(args.spin_time)
    try:
        try:
            msg_class = _topic_class(graph, args.topic, None, wait_s=5.0)
        except (LookupError, ImportError, AttributeError) as error:
            print(error, file=sys.stderr)
            return 1
        arrivals = deque(maxlen=args.window + 1)
        graph.node.create_subscription(msg_class, args.topic,
                                       lambda _msg: arrivals.append(time.monotonic()),
                                       _subscription_qos(graph, args.topic))
        next_report = time.monotonic() + 1.0
        while True:
            graph.spin_for(0.05)
            if time.monotonic() < next_report:
                continue
            next_report += 1.0
            if len(arrivals) < 2:
                print('no new messages')
                continue
            stamps = list(arrivals)
            gaps = [b - a for a, b in zip(stamps, stamps[1:], strict=False)]
            mean = sum(gaps) / len(gaps)
            std = math.sqrt(sum((g - mean) ** 2 for g in gaps) / len(gaps))
            print(f'average rate: {1.0 / mean:.3f}\n\tmin: {min(gaps):.3f}s max: '
                  f'{max(gaps):.3f}s std dev: {std:.5f}s window: {len(gaps)}', flush=True)
    except KeyboardInterrupt:
        return 0
    finally:
        graph.close()


_PARAMETER_LABELS = {1: 'Boolean', 2: 'Integer', 3: 'Double', 4: 'String', 5: 'Byte array',
                     6: 'Boolean array', 7: 'Integer array', 8: 'Double array',
                     9: 'String array'}
_PARAMETER_FIELDS = {1: 'bool_value', 2: 'integer_value', 3: 'double_value', 4: 'string_value',
                     5: 'byte_array_value', 6: 'bool_array_value', 7: 'integer_array_value',
                     8: 'double_array_value', 9: 'string_array_value'}


def cmd_param_get(args) -> int:
    from rcl_interfaces.srv import GetParameters
    graph = _Graph(0.0)
    try:
        node_name = args.node_name if args.node_name.startswith('/') else '/' + args.node_name
        client = graph.node.create_client(GetParameters, f'{node_name}/get_parameters')
        if not client.wait_for_service(timeout_sec=args.spin_time + 5.0):
            print('Node not found', file=sys.stderr)
            return 1
        future = client.call_async(GetParameters.Request(names=[args.parameter_name]))
        deadline = time.monotonic() + 5.0
        while not future.done() and time.monotonic() < deadline:
            graph.spin_for(0.05)
        if not future.done():
            print('Exception while calling service of node '
                  f"'{node_name}': timed out", file=sys.stderr)
            return 1
        values = future.result().values
    finally:
        graph.close()
    if not values or values[0].type == 0:
        print('Parameter not set.')
        return 1
    value = values[0]
    shown = getattr(value, _PARAMETER_FIELDS[value.type])
    if value.type == 1:
        shown = 'True' if shown else 'False'
    elif hasattr(shown, 'tolist'):
        shown = shown.tolist()
    print(f'{_PARAMETER_LABELS[value.type]} value is: {shown}')
    return 0


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(prog='ros2', description='ros2 is an extensible command-line '
                                     'tool for ROS 2 (roboroos subset).')
    commands = parser.add_subparsers(dest='command', required=True)

    run = commands.add_parser('run', help='Run a package specific executable')
    run.add_argument('package')
    run.add_argument('executable')
    run.add_argument('argv', nargs=argparse.REMAINDER)
    run.set_defaults(func=cmd_run)

    def with_spin_time(sub):
        sub.add_argument('--spin-time', type=float, default=2.0,
                         help='Spin time in seconds to wait for discovery (default: 2.0)')
        return sub

    node = commands.add_parser('node', help='Various node related sub-commands')
    node_verbs = node.add_subparsers(dest='verb', required=True)
    with_spin_time(node_verbs.add_parser('list', help='Output a list of available nodes')
                   ).set_defaults(func=cmd_node_list)

    topic = commands.add_parser('topic', help='Various topic related sub-commands')
    topic_verbs = topic.add_subparsers(dest='verb', required=True)
    topic_list = with_spin_time(topic_verbs.add_parser('list', help='Output a list of topics'))
    topic_list.add_argument('-t', '--show-types', action='store_true')
    topic_list.set_defaults(func=cmd_topic_list)
    info = with_spin_time(topic_verbs.add_parser('info', help='Print information about a topic'))
    info.add_argument('topic')
    info.set_defaults(func=cmd_topic_info)
    echo = with_spin_time(topic_verbs.add_parser('echo', help='Output messages from a topic'))
    echo.add_argument('topic')
    echo.add_argument('message_type', nargs='?')
    echo.add_argument('--once', action='store_true', help='Print the first message and exit')
    echo.add_argument('--truncate-length', '-l', type=int, default=128,
                      help='Truncate strings and arrays longer than this (default: 128)')
    echo.set_defaults(func=cmd_topic_echo)
    hz = with_spin_time(topic_verbs.add_parser('hz', help='Print the average publishing rate'))
    hz.add_argument('topic')
    hz.add_argument('--window', '-w', type=int, default=10000)
    hz.set_defaults(func=cmd_topic_hz)

    param = commands.add_parser('param', help='Various param related sub-commands')
    param_verbs = param.add_subparsers(dest='verb', required=True)
    get = with_spin_time(param_verbs.add_parser('get', help='Get parameter'))
    get.add_argument('node_name')
    get.add_argument('parameter_name')
    get.set_defaults(func=cmd_param_get)
    return parser


def main(argv=None) -> int:
    args = build_parser().parse_args(argv)
    return args.func(args)


if __name__ == '__main__':
    sys.exit(main())
