"""The evaluation studies on the real graph: graph runner, scenarios, metrics, tables, plots."""
