# tests for session (filled in by this change)
