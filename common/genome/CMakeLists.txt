# strider_genome: filled in by its owner
