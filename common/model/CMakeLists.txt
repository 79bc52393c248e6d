# strider_model: filled in by its owner
