"""The arena: a whole match in simulated time in one process, driving the nodes' cores."""
