# strider_path: filled in by its owner
