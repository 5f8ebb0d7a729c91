"""Fewer passes of Python's cyclic garbage collector, for a process that plays simulated time.

A match allocates millions of short-lived containers (tuples, dataclasses, messages) and keeps
a few hundred thousand long-lived ones (modules, the world, the recording). With the default
threshold (700 allocations) the collector runs a young pass every few hundred microseconds of
CPU and a full pass now and then, each walking what is still alive: 3 % of an arena match's
CPU (`gc.callbacks`, scripts/arena.py --seed 3, 20 s, 2026-12-25). Freezing what exists after
the imports and letting the young generation grow to YOUNG_THRESHOLD objects takes that to
1.4 %. A young pass then takes about 10 ms, which the arena's simulated clock does not see but a
real-time node's 1 kHz loop would: the nodes keep the default.
"""
import gc

YOUNG_THRESHOLD = 20_000        # allocations less frees before a young pass (default 700)
OLDER_THRESHOLD = 20            # young passes before a middle one, middle before a full one


def fewer_collections() -> None:
    """Freeze every object alive now (never collected again) and raise the thresholds."""
    gc.collect()
    gc.freeze()
    gc.set_threshold(YOUNG_THRESHOLD, OLDER_THRESHOLD, OLDER_THRESHOLD)
