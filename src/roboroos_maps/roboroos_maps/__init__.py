"""MAPS potential-field team planner and the broadcast RF link (paper sections 2.3-2.4)."""
