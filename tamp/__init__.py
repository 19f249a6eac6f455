"""tamp: task and motion planning with PDDL and streams."""
