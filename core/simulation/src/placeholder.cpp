// Filled in by the simulation work of this change.
