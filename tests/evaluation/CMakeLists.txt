# tests for evaluation (filled in by this change)
