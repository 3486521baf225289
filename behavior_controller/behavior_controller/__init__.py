"""behavior_controller: BehaviorTree.CPP v4 missions on py_trees, the DEC node library and knowledge bases."""
