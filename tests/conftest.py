"""Suite-wide settings: localhost-only DDS discovery for everything the tests start, SIGTERM
treated like Ctrl-C so that fixtures still stop the node processes they started, and at the end
the Fast DDS shared-memory files that the nodes the tests killed left in /dev/shm removed
(roboroos_common.dds_shm: only files no process uses)."""
import os
import signal

from roboroos_common import dds_shm

os.environ['ROS_AUTOMATIC_DISCOVERY_RANGE'] = 'LOCALHOST'
os.environ.setdefault('RMW_IMPLEMENTATION', 'rmw_fastrtps_cpp')


def _interrupt(signum, frame):
    raise KeyboardInterrupt(f'signal {signum}')


def pytest_configure(config):
    signal.signal(signal.SIGTERM, _interrupt)


def pytest_sessionfinish(session, exitstatus):
    if os.path.isdir('/dev/shm'):
        dds_shm.remove_stale_files('/dev/shm')
