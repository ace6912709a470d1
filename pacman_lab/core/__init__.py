"""Core: run modes, seeds, paths, the paper's numbers, tables and reports."""
