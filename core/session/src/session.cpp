// Filled in by the session work of this change.
