# tests for plants (owned by the plants work)
