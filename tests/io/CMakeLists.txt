# tests for io (filled in by this change)
