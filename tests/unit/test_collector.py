"""collector.fewer_collections: what exists is frozen, young passes come less often, and garbage
cycles made afterwards are still collected."""
import gc
import weakref

import pytest

from roboroos_common import collector


@pytest.fixture
def restore_collector():
    threshold = gc.get_threshold()
    yield
    gc.unfreeze()
    gc.set_threshold(*threshold)


class _Node:
    pass


def test_existing_objects_are_frozen_and_the_thresholds_raised(restore_collector):
    collector.fewer_collections()
    assert gc.get_freeze_count() > 0
    assert gc.get_threshold() == (collector.YOUNG_THRESHOLD, collector.OLDER_THRESHOLD,
                                  collector.OLDER_THRESHOLD)


def test_a_cycle_made_afterwards_is_still_collected_without_asking(restore_collector):
    collector.fewer_collections()
    node = _Node()
    node.self = node                   # a cycle: reference counting alone never frees it
    alive = weakref.ref(node)
    del node
    # more new containers than the young threshold set off a young pass by themselves
    kept = [[] for _ in range(2 * collector.YOUNG_THRESHOLD)]
    assert alive() is None
    del kept
