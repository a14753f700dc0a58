# tests for pipeline (filled in by this change)
