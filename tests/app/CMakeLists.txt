# tests for app (filled in by this change)
