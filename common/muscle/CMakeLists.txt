# strider_muscle: filled in by its owner
