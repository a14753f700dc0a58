// Filled in by the pipeline work of this change.
