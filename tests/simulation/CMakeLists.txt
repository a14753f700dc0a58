# tests for simulation (filled in by this change)
