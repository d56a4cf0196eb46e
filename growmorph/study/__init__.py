"""Comparison studies: metrics, a study runner, datasets and figures."""
