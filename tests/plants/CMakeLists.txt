# tests for plants
