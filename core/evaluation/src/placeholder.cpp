// Filled in by the evaluation work of this change.
