# strider_sim: filled in by its owner
