# core tests (being written)
