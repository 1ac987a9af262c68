"""Event sinks that record planner runs: MCAP files and rerun streams."""
