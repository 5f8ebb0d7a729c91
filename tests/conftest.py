"""Suite-wide settings: localhost-only DDS discovery for everything the tests start, and SIGTERM
treated like Ctrl-C so that fixtures still stop the node processes they started."""
import os
import signal

os.environ['ROS_AUTOMATIC_DISCOVERY_RANGE'] = 'LOCALHOST'
os.environ.setdefault('RMW_IMPLEMENTATION', 'rmw_fastrtps_cpp')


def _interrupt(signum, frame):
    raise KeyboardInterrupt(f'signal {signum}')


def pytest_configure(config):
    signal.signal(signal.SIGTERM, _interrupt)
